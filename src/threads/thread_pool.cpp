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
        shared_ = false;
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

namespace {
constexpr uint64_t kEntryClosed = uint64_t(1) << 31;
constexpr uint64_t kEntryCount = kEntryClosed - 1;
}  // namespace

void ThreadPool::run_shared(const std::function<void(int)>& fn) {
    if (workers_ == 1) {
        fn(0);
        return;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = &fn;
        shared_ = true;
        const uint64_t generation = generation_.load() + 1;
        entry_.store((generation & 0xFFFFFFFFu) << 32);
        left_.store(0);
        generation_.store(generation, std::memory_order_release);
    }
    wake_.notify_all();
    call(fn, 0);
    const uint32_t entered = uint32_t(entry_.fetch_or(kEntryClosed) & kEntryCount);
    for (int spin = 0; left_.load(std::memory_order_acquire) != entered; ++spin) {
        if (spin < spin_limit_) {
            cpu_relax();
        } else {
            std::unique_lock<std::mutex> lock(mutex_);
            done_.wait(lock, [&] { return left_.load() == entered; });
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

// Enters the shared job of `generation` unless the caller has closed it (or posted a later one).
bool ThreadPool::enter_shared(uint64_t generation) {
    uint64_t entry = entry_.load(std::memory_order_acquire);
    while (entry >> 32 == (generation & 0xFFFFFFFFu) && !(entry & kEntryClosed)) {
        if (entry_.compare_exchange_weak(entry, entry + 1, std::memory_order_acq_rel)) return true;
    }
    return false;
}

namespace {
thread_local bool t_pool_thread = false;
}

bool ThreadPool::on_worker_thread() { return t_pool_thread; }

void ThreadPool::worker_loop(int worker) {
    t_pool_thread = true;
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
        const std::function<void(int)>* job;
        bool shared;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            // The job and its generation together: a worker late for one run_shared job may find
            // a later one (or the destructor's) here.
            now = generation_.load();
            job = job_;
            shared = shared_;
        }
        seen = now;
        if (stopping_.load()) return;
        if (shared) {
            if (!enter_shared(now)) continue;
            call(*job, worker);
            std::lock_guard<std::mutex> lock(mutex_);
            left_.fetch_add(1, std::memory_order_acq_rel);
            done_.notify_all();
            continue;
        }
        call(*job, worker);
        if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
            std::lock_guard<std::mutex> lock(mutex_);
            done_.notify_all();
        }
    }
}

}  // namespace tessera::detail
