#include "threads/thread_pool.h"

#include <algorithm>
#include <utility>

namespace tessera::detail {

namespace {
// About as long as a short phase takes to start on another core; then sleep (OpenSWR spins a
// few thousand iterations too).
constexpr int kSpinIterations = 20000;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}
}  // namespace

ThreadPool::ThreadPool(int workers)
    : workers_(workers < 1 ? 1 : workers),
      spin_limit_(unsigned(workers_) <= std::max(1u, std::thread::hardware_concurrency())
                      ? kSpinIterations
                      : 0) {
    for (int i = 1; i < workers_; ++i) threads_.emplace_back([this, i] { worker_loop(i); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_.store(true);
        generation_.fetch_add(1);
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
}

void ThreadPool::call(const std::function<void(int)>& fn, int worker) {
    try {
        fn(worker);
    } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
    }
}

void ThreadPool::run(const std::function<void(int)>& fn) {
    if (workers_ == 1) {
        fn(0);  // no other worker to wait for: an exception goes straight to the caller
        return;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = &fn;
        remaining_.store(workers_ - 1);
        generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    call(fn, 0);
    for (int spin = 0; remaining_.load(std::memory_order_acquire) != 0; ++spin) {
        if (spin < spin_limit_) {
            cpu_relax();
        } else {
            std::unique_lock<std::mutex> lock(mutex_);
            done_.wait(lock, [this] { return remaining_.load() == 0; });
            break;
        }
    }
    std::exception_ptr error;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        error = std::exchange(error_, nullptr);
    }
    if (error) std::rethrow_exception(error);
}

void ThreadPool::worker_loop(int worker) {
    uint64_t seen = 0;
    for (;;) {
        uint64_t now = generation_.load(std::memory_order_acquire);
        for (int spin = 0; now == seen && spin < spin_limit_; ++spin) {
            cpu_relax();
            now = generation_.load(std::memory_order_acquire);
        }
        if (now == seen) {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] { return generation_.load() != seen; });
            now = generation_.load();
        }
        seen = now;
        if (stopping_.load()) return;
        const std::function<void(int)>* job;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            job = job_;
        }
        call(*job, worker);
        if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
            std::lock_guard<std::mutex> lock(mutex_);
            done_.notify_all();
        }
    }
}

}  // namespace tessera::detail
