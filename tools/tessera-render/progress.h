// A progress line on stderr, shown only once the work has taken longer than a moment: on a
// terminal one line rewritten in place, elsewhere a line a second at most.
#pragma once

#include <chrono>
#include <string>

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

}  // namespace tessera::cli
