// The pipeline's recorded commands and how they run: on the calling thread at finish(), or, once
// flush() hands them over, on the pipeline's submission thread, which takes worker 0's place in
// the pool so that the caller goes on while they run (seed section 6: submitted "precisely how
// OpenGL submits work to the GPU").
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <span>
#include <thread>
#include <variant>
#include <vector>

#include "pipeline/pipeline_context.h"
#include "tessera/status.h"

namespace tessera::detail {

// Pipeline::submit_clear's: the target's colour image filled with `colour`, its depth image
// with `depth`, its stencil image with `stencil` (whichever it has).
struct RecordedClear {
    Framebuffer target;
    Rgba8 colour;       // for RGBA8 targets
    vec4 float_colour;  // for float ones, as their texels store it
    float depth;
    uint8_t stencil;
    int width, height;
};

using RecordedCommand = std::variant<PendingDraw, RecordedClear>;

// The target checked as a clear needs it: an image at least, non-empty, both of one size.
Status check_clear_target(const Framebuffer& target, int& width, int& height);
void clear_target(PipelineContext& context, const RecordedClear& clear);
// Pipeline::resolve's rows split over the workers (src/pipeline/resolve_image.cpp), `out`
// already prepared (detail::prepare_resolve).
void resolve_image(PipelineContext& context, const ColorImage& image, ColorImage& out);

// A hash of the draw's vertex bytes and index values: debug builds compare the one taken at
// submit with the one at run time.
uint64_t input_checksum(const PendingDraw& draw);

// The commands in order: consecutive draws through run_draws (one schedule per run of draws to
// one target), clears between them. Each draw's stats are appended to `stats`; stops at the
// first error (the commands after it are not done) and rethrows a shader's exception.
Status run_commands(PipelineContext& context, std::span<const RecordedCommand> commands,
                    std::vector<DrawStats>& stats);

class Submission {
  public:
    explicit Submission(PipelineContext& context);
    ~Submission();  // waits for the flushed work; recorded commands not flushed are dropped
    Submission(const Submission&) = delete;
    Submission& operator=(const Submission&) = delete;

    // The caller's: the pipeline is used from one thread at a time.
    void record(RecordedCommand command);
    // Hands the recorded commands to the submission thread (started on first use).
    void flush();
    // Waits until the flushed commands are done (the recorded ones stay recorded).
    void wait();
    // The recorded commands (run on the calling thread if nothing is in flight) and the flushed
    // ones done: the stats of every draw since the last finish, in order, or the first error;
    // a shader's exception is rethrown.
    Result<std::vector<DrawStats>> finish();
    // Stats that finish() will return before those of the draws still to come.
    void keep(std::span<const DrawStats> stats);
    // Runs fn on the calling thread, as worker 0, if nothing is recorded or in flight (true);
    // otherwise returns false without running it.
    template <class Fn>
    bool run_if_idle(Fn&& fn) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!idle_locked()) return false;
            running_ = true;
            update_busy_locked();
        }
        RunningHere done(*this);
        fn();
        return true;
    }
    // Draws recorded or in flight.
    size_t outstanding_draws() const;
    // When the latest run of commands ended.
    std::chrono::steady_clock::time_point completed_at() const;
    // Starts what is recorded and waits for all of it: what a resource about to be destroyed
    // calls (work_in_flight.h).
    void drain();

  private:
    struct RunningHere {  // ends run_if_idle's and finish's runs on the calling thread
        Submission& s;
        explicit RunningHere(Submission& submission) : s(submission) {}
        ~RunningHere();
    };
    bool flushed_done_locked() const { return flushed_.empty() && !running_; }
    bool idle_locked() const { return recorded_.empty() && flushed_done_locked(); }
    void update_busy_locked();
    void flush_locked();
    void run_and_collect(std::span<const RecordedCommand> commands);
    void runner_loop();

    PipelineContext& context_;
    mutable std::mutex mutex_;
    std::condition_variable wake_, idle_;
    std::vector<RecordedCommand> recorded_;  // not yet handed over
    std::vector<RecordedCommand> flushed_;   // handed to the runner, not yet taken
    bool running_ = false;                   // commands are running (here or on the runner)
    bool busy_ = false;                      // counted in g_busy_submissions
    bool stopping_ = false;
    size_t outstanding_draws_ = 0;
    std::vector<DrawStats> done_;  // since the last finish
    Status error_;
    std::exception_ptr exception_;
    std::chrono::steady_clock::time_point completed_at_;
    std::thread runner_;
};

}  // namespace tessera::detail
