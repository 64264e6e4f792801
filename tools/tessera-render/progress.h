// A progress line on stderr, shown only once the work has taken longer than a moment: on a
// terminal one line rewritten in place, elsewhere a line a second at most.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace tessera::cli {

class Progress {
  public:
    Progress();
    ~Progress();  // ends a line left open on the terminal

    void update(const std::string& text);
    void done();

  private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point start_, last_;
    bool terminal_ = false, shown_ = false;
};

// For one long call that cannot report progress itself (loading a file): on a terminal, shows
// "text..." on stderr once the call has taken longer than a moment and erases it when the call
// ends. Elsewhere it prints nothing, so that a command that fails writes exactly one line (its
// error) to a pipe or a log.
class SlowStepNotice {
  public:
    explicit SlowStepNotice(std::string text);
    ~SlowStepNotice();
    SlowStepNotice(const SlowStepNotice&) = delete;
    SlowStepNotice& operator=(const SlowStepNotice&) = delete;

  private:
    std::mutex mutex_;
    std::condition_variable finished_;
    bool done_ = false, shown_ = false;
    std::thread waiter_;
};

}  // namespace tessera::cli
