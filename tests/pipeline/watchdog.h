// A deadline for tests that could hang (a worker stuck at a barrier, a pool that never stops):
// past it, the watchdog names the test and aborts the process, which CI reports as a failure,
// instead of the test hanging until an outer timeout.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>

#include "texture/address_space_limit.h"

namespace tessera::test {

class Watchdog {
  public:
    // Sanitizer builds run several times slower: they get four times the time.
    Watchdog(std::string what, std::chrono::seconds limit) : what_(std::move(what)) {
        const auto deadline = limit * (kSanitized ? 4 : 1);
        thread_ = std::thread([this, deadline] {
            std::unique_lock<std::mutex> lock(mutex_);
            if (!done_cv_.wait_for(lock, deadline, [this] { return done_; })) {
                std::fprintf(stderr, "watchdog: %s did not finish within %lld s: deadlock?\n",
                             what_.c_str(), static_cast<long long>(deadline.count()));
                std::fflush(stderr);
                std::abort();
            }
        });
    }
    ~Watchdog() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            done_ = true;
        }
        done_cv_.notify_all();
        thread_.join();
    }
    Watchdog(const Watchdog&) = delete;
    Watchdog& operator=(const Watchdog&) = delete;

  private:
    std::string what_;
    std::mutex mutex_;
    std::condition_variable done_cv_;
    bool done_ = false;
    std::thread thread_;
};

}  // namespace tessera::test
