#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace tessera::cli {

namespace {
constexpr std::chrono::milliseconds kQuiet{1500};  // no progress for work shorter than this
}

Progress::Progress() : start_(Clock::now()), last_(start_), terminal_(isatty(2) == 1) {}

Progress::~Progress() { done(); }

void Progress::update(const std::string& text) {
    const Clock::time_point now = Clock::now();
    if (now - start_ < kQuiet) return;
    if (terminal_) {
        if (now - last_ < std::chrono::milliseconds(100) && shown_) return;
        std::fprintf(stderr, "\r\033[Ktessera-render: %s", text.c_str());
    } else {
        if (now - last_ < std::chrono::seconds(1) && shown_) return;
        std::fprintf(stderr, "tessera-render: %s\n", text.c_str());
    }
    std::fflush(stderr);
    last_ = now;
    shown_ = true;
}

void Progress::done() {
    if (shown_ && terminal_) std::fprintf(stderr, "\n");
    shown_ = false;
}

SlowStepNotice::SlowStepNotice(std::string text) {
    if (isatty(2) != 1) return;
    waiter_ = std::thread([this, text = std::move(text)] {
        std::unique_lock lock(mutex_);
        if (!finished_.wait_for(lock, kQuiet, [this] { return done_; })) {
            std::fprintf(stderr, "tessera-render: %s...", text.c_str());
            std::fflush(stderr);
            shown_ = true;
        }
    });
}

SlowStepNotice::~SlowStepNotice() {
    {
        std::lock_guard lock(mutex_);
        done_ = true;
    }
    finished_.notify_one();
    if (waiter_.joinable()) waiter_.join();
    if (shown_) std::fputs("\r\033[K", stderr);
}

}  // namespace tessera::cli
