// A pool of worker threads created once. run(fn) calls fn(worker) for every worker index in
// [0, size()) at once and returns when all have finished; the calling thread is worker 0.
// Workers spin briefly before sleeping, so back-to-back phases of a batch start quickly.
// An exception thrown by fn in any worker ends that worker's part of the job only: run() still
// waits for every worker to return, then rethrows the first exception on the calling thread, so
// no worker is left inside fn and the pool stays ready for the next run().
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tessera::detail {

class ThreadPool {
  public:
    explicit ThreadPool(int workers);  // workers >= 1, the caller included
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return workers_; }
    // Whether the calling thread is one of a pool's own threads (not a caller of run).
    static bool on_worker_thread();
    void run(const std::function<void(int worker)>& fn);

    // For work that any subset of the workers can finish (a shared queue the caller drains
    // too): the caller runs fn(0); the others run it if they start before the caller's part
    // returns, and those that do are waited for. A worker that another process keeps off its core
    // when the job is posted thus never delays the caller.
    void run_shared(const std::function<void(int worker)>& fn);

  private:
    void worker_loop(int worker);
    void call(const std::function<void(int)>& fn, int worker);
    bool enter_shared(uint64_t generation);

    int workers_;
    // Spinning only pays while every worker has a core of its own; with more workers than
    // cores a spinning thread takes time from the one it waits for, so they sleep at once.
    int spin_limit_;
    std::vector<std::thread> threads_;
    const std::function<void(int)>* job_ = nullptr;
    bool shared_ = false;  // the job is run_shared's
    std::atomic<uint64_t> generation_{0};
    std::atomic<int> remaining_{0};
    // run_shared's: the job's generation (high 32 bits), closed (bit 31), workers that entered.
    std::atomic<uint64_t> entry_{0};
    std::atomic<uint32_t> left_{0};  // entered workers that have returned
    std::atomic<bool> stopping_{false};
    std::exception_ptr error_;  // the first exception of the current run, under mutex_
    std::mutex mutex_;
    std::condition_variable wake_, done_;
};

}  // namespace tessera::detail
