// Recorded commands run in order, here or on the submission thread.
#include "pipeline/submission.h"

#include <cstring>
#include <string>
#include <type_traits>

#include "pipeline/draw_loop.h"
#include "pipeline/work_in_flight.h"

namespace tessera::detail {

namespace {

#ifndef NDEBUG
// Debug builds check that a draw's vertices and indices did not change between submit and run
// (the rule of Pipeline::submit): a change there would draw what the caller did not submit.
Status check_unchanged(const PendingDraw& draw, size_t position) {
    if (draw.input_checksum == input_checksum(draw)) return Status::success();
    return {ErrorCode::invalid_argument,
            "finish: the vertices or indices of submitted draw " + std::to_string(position) +
                " changed before it ran (they must stay unchanged until finish() returns); "
                "it and the draws after it were not done"};
}
#endif

}  // namespace

uint64_t input_checksum(const PendingDraw& draw) {
    // FNV-1a over 64-bit words, then the indices' values: enough to notice a change.
    uint64_t h = 14695981039346656037ull;
    auto mix = [&h](uint64_t v) { h = (h ^ v) * 1099511628211ull; };
    const auto* bytes = static_cast<const unsigned char*>(draw.vertices);
    size_t i = 0;
    for (; i + 8 <= draw.vertex_bytes; i += 8) {
        uint64_t word;
        std::memcpy(&word, bytes + i, 8);
        mix(word);
    }
    for (; i < draw.vertex_bytes; ++i) mix(bytes[i]);
    for (size_t k = 0; k < draw.indices.size(); ++k) mix(draw.indices[k]);
    return h;
}

Status run_commands(PipelineContext& context, std::span<const RecordedCommand> commands,
                    std::vector<DrawStats>& stats) {
    std::vector<PendingDraw> draws;
    size_t draw_position = 0;
    auto run_recorded_draws = [&]() -> Status {
        if (draws.empty()) return Status::success();
        Result<std::vector<DrawStats>> r = run_draws(context, draws);
        draws.clear();
        if (!r.ok()) return r.status();
        stats.insert(stats.end(), r->begin(), r->end());
        return Status::success();
    };
    for (const RecordedCommand& command : commands) {
        if (const PendingDraw* draw = std::get_if<PendingDraw>(&command)) {
#ifndef NDEBUG
            if (Status s = check_unchanged(*draw, draw_position); !s.ok()) {
                if (Status earlier = run_recorded_draws(); !earlier.ok()) return earlier;
                return s;
            }
#endif
            ++draw_position;
            draws.push_back(*draw);
            continue;
        }
        if (Status s = run_recorded_draws(); !s.ok()) return s;
        clear_target(context, std::get<RecordedClear>(command));
    }
    return run_recorded_draws();
}

Submission::Submission(PipelineContext& context) : context_(context) { register_submission(this); }

Submission::~Submission() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        recorded_.clear();
        outstanding_draws_ = 0;
    }
    wake_.notify_all();
    if (runner_.joinable()) runner_.join();
    {
        std::lock_guard<std::mutex> lock(mutex_);
        running_ = false;
        flushed_.clear();
        update_busy_locked();
    }
    idle_.notify_all();
    unregister_submission(this);
}

void Submission::update_busy_locked() {
    const bool busy = !idle_locked();
    if (busy == busy_) return;
    busy_ = busy;
    g_busy_submissions.fetch_add(busy ? 1 : -1, std::memory_order_acq_rel);
}

void Submission::record(RecordedCommand command) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (std::holds_alternative<PendingDraw>(command)) ++outstanding_draws_;
    recorded_.push_back(std::move(command));
    update_busy_locked();
}

void Submission::flush_locked() {
    if (recorded_.empty()) return;
    flushed_.insert(flushed_.end(), std::make_move_iterator(recorded_.begin()),
                    std::make_move_iterator(recorded_.end()));
    recorded_.clear();
    if (!runner_.joinable()) runner_ = std::thread([this] { runner_loop(); });
    wake_.notify_one();
}

void Submission::flush() {
    std::lock_guard<std::mutex> lock(mutex_);
    flush_locked();
}

void Submission::wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return flushed_done_locked(); });
}

void Submission::drain() {
    std::unique_lock<std::mutex> lock(mutex_);
    flush_locked();
    idle_.wait(lock, [this] { return flushed_done_locked(); });
}

size_t Submission::outstanding_draws() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return outstanding_draws_;
}

std::chrono::steady_clock::time_point Submission::completed_at() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return completed_at_;
}

void Submission::keep(std::span<const DrawStats> stats) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_.insert(done_.begin(), stats.begin(), stats.end());
}

Submission::RunningHere::~RunningHere() {
    const auto end = std::chrono::steady_clock::now();
    {
        std::lock_guard<std::mutex> lock(s.mutex_);
        s.completed_at_ = end;
        s.running_ = false;
        s.update_busy_locked();
    }
    s.idle_.notify_all();
    s.wake_.notify_one();  // the runner waits for runs here to end
}

// Runs commands (on whichever thread), then records their stats, error or exception and the
// end of the run.
void Submission::run_and_collect(std::span<const RecordedCommand> commands) {
    PipelineWorkScope scope;
    std::vector<DrawStats> stats;
    Status status;
    std::exception_ptr exception;
    try {
        status = run_commands(context_, commands, stats);
    } catch (...) {
        exception = std::current_exception();
    }
    size_t draws = 0;
    for (const RecordedCommand& c : commands) draws += std::holds_alternative<PendingDraw>(c);
    const auto end = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    completed_at_ = end;
    done_.insert(done_.end(), stats.begin(), stats.end());
    outstanding_draws_ -= draws;
    if (!error_.ok() || exception_) return;  // the first failure is the one reported
    if (!status.ok()) error_ = std::move(status);
    exception_ = exception;
}

void Submission::runner_loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        wake_.wait(lock, [this] { return stopping_ || (!flushed_.empty() && !running_); });
        if (flushed_.empty()) return;  // stopping, and nothing flushed is left
        std::vector<RecordedCommand> commands = std::move(flushed_);
        flushed_.clear();
        // After a failure the later commands are not done: finish() reports the failure.
        const bool skip = !error_.ok() || exception_;
        running_ = true;
        lock.unlock();
        if (!skip) run_and_collect(commands);
        lock.lock();
        if (skip)
            for (const RecordedCommand& c : commands)
                outstanding_draws_ -= std::holds_alternative<PendingDraw>(c);
        running_ = false;
        update_busy_locked();
        idle_.notify_all();
    }
}

Result<std::vector<DrawStats>> Submission::finish() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (flushed_.empty() && !running_ && error_.ok() && !exception_ && !recorded_.empty()) {
        // Nothing in flight: the recorded commands run here, the caller as worker 0.
        std::vector<RecordedCommand> commands = std::move(recorded_);
        recorded_.clear();
        running_ = true;
        lock.unlock();
        {
            RunningHere done(*this);
            run_and_collect(commands);
        }
        lock.lock();
    } else {
        flush_locked();
        idle_.wait(lock, [this] { return flushed_done_locked(); });
    }
    std::vector<DrawStats> stats = std::move(done_);
    done_.clear();
    Status error = std::exchange(error_, Status::success());
    std::exception_ptr exception = std::exchange(exception_, nullptr);
    outstanding_draws_ = 0;
    update_busy_locked();
    lock.unlock();
    if (exception) std::rethrow_exception(exception);
    if (!error.ok()) return error;
    return stats;
}

}  // namespace tessera::detail
