// The worker pool (src/threads/thread_pool.cpp): every worker index once per run, all at once,
// the caller as worker 0, exceptions carried to the caller after every worker has returned, and
// a pool that stays usable after them; run_shared's optional participation.
#include "threads/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace tessera::detail {
namespace {

using Clock = std::chrono::steady_clock;

TEST(ThreadPool, EveryWorkerOnceAndTheCallerIsWorkerZero) {
    for (int workers : {1, 2, 3, 8}) {
        ThreadPool pool(workers);
        ASSERT_EQ(pool.size(), workers);
        std::vector<std::atomic<int>> calls(static_cast<size_t>(workers));
        std::atomic<bool> caller_was_zero{false};
        const std::thread::id caller = std::this_thread::get_id();
        pool.run([&](int w) {
            calls[size_t(w)].fetch_add(1);
            if (std::this_thread::get_id() == caller) caller_was_zero = (w == 0);
        });
        for (int w = 0; w < workers; ++w) EXPECT_EQ(calls[size_t(w)].load(), 1) << w;
        EXPECT_TRUE(caller_was_zero.load());
    }
}

// All workers are inside fn at the same time: each waits (with a deadline, so a broken pool
// fails instead of hanging) until every other has arrived.
TEST(ThreadPool, WorkersRunAtOnce) {
    constexpr int kWorkers = 4;
    ThreadPool pool(kWorkers);
    std::atomic<int> arrived{0};
    std::atomic<int> met{0};
    pool.run([&](int) {
        arrived.fetch_add(1);
        const Clock::time_point deadline = Clock::now() + std::chrono::seconds(20);
        while (arrived.load() < kWorkers && Clock::now() < deadline) std::this_thread::yield();
        if (arrived.load() == kWorkers) met.fetch_add(1);
    });
    EXPECT_EQ(met.load(), kWorkers);
}

// run() returns only when every worker has finished: the work of all of them is visible.
TEST(ThreadPool, RunWaitsForEveryWorker) {
    ThreadPool pool(3);
    for (int round = 0; round < 2000; ++round) {
        std::vector<int> out(3, -1);  // plain ints: run() must publish them
        pool.run([&](int w) {
            if (w == 2 && round % 100 == 0)
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            out[size_t(w)] = round + w;
        });
        for (int w = 0; w < 3; ++w) ASSERT_EQ(out[size_t(w)], round + w) << "round " << round;
    }
}

TEST(ThreadPool, AnExceptionReachesTheCallerAfterAllWorkersReturn) {
    ThreadPool pool(4);
    std::atomic<int> finished{0};
    try {
        pool.run([&](int w) {
            if (w == 1) throw std::runtime_error("worker 1 failed");
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            finished.fetch_add(1);
        });
        ADD_FAILURE() << "run() did not rethrow";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "worker 1 failed");
        EXPECT_EQ(finished.load(), 3) << "run() returned before the other workers finished";
    }
    // Thrown by every worker: one of them arrives, and the pool still works.
    EXPECT_THROW(pool.run([](int) { throw std::logic_error("all"); }), std::logic_error);
    std::atomic<int> calls{0};
    pool.run([&](int) { calls.fetch_add(1); });
    EXPECT_EQ(calls.load(), 4);
}

// run_shared: the caller always takes part; the others take part only if they start before the
// caller's part is done, and the caller waits for exactly those: every item of a shared queue is
// taken once, and no worker is still in the job (or enters it) after run_shared has returned,
// even when a worker that entered is slow to leave.
TEST(ThreadPool, RunSharedWaitsForTheWorkersThatEnteredOnly) {
    for (int workers : {1, 2, 3, 8}) {
        ThreadPool pool(workers);
        for (int round = 0; round < 500; ++round) {
            constexpr int kItems = 64;
            std::vector<int> taken(kItems, 0);  // plain ints: run_shared must publish them
            std::atomic<int> next{0};
            std::atomic<bool> returned{false};
            std::atomic<int> late{0};
            std::atomic<bool> caller_ran{false};
            pool.run_shared([&](int w) {
                if (returned.load()) late.fetch_add(1);
                if (w == 0) caller_ran = true;
                for (int i; (i = next.fetch_add(1)) < kItems;) ++taken[size_t(i)];
                if (w != 0 && round % 50 == 0)
                    std::this_thread::sleep_for(std::chrono::milliseconds(1));
                if (returned.load()) late.fetch_add(1);
            });
            returned = true;
            ASSERT_TRUE(caller_ran.load());
            for (int i = 0; i < kItems; ++i) ASSERT_EQ(taken[size_t(i)], 1) << "item " << i;
            ASSERT_EQ(late.load(), 0) << "a worker ran the job after run_shared returned";
        }
        // A worker's exception reaches the caller; the pool goes on with both kinds of job.
        std::atomic<int> entered{0};
        try {
            pool.run_shared([&](int w) {
                entered.fetch_add(1);
                if (w == 0) throw std::runtime_error("caller failed");
            });
            ADD_FAILURE() << "run_shared did not rethrow";
        } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "caller failed");
        }
        EXPECT_GE(entered.load(), 1);
        std::atomic<int> calls{0};
        pool.run([&](int) { calls.fetch_add(1); });
        EXPECT_EQ(calls.load(), workers);
    }
}

// More workers than cores (they sleep rather than spin) and pools made and destroyed in a loop.
TEST(ThreadPool, OversubscribedPoolsComeAndGo) {
    const int workers = int(std::max(2u, std::thread::hardware_concurrency())) * 3;
    for (int i = 0; i < 50; ++i) {
        ThreadPool pool(workers);
        std::atomic<int> sum{0};
        for (int r = 0; r < 20; ++r) pool.run([&](int w) { sum.fetch_add(w + 1); });
        EXPECT_EQ(sum.load(), 20 * workers * (workers + 1) / 2);
        // Destroyed right after shared jobs that most workers were too late to enter: they
        // must still see the pool stop (not take the stop for a job they missed).
        std::atomic<int> items{0};
        for (int r = 0; r < 20; ++r) {
            std::atomic<int> next{0};
            pool.run_shared([&](int) {
                while (next.fetch_add(1) < 1000) items.fetch_add(1);
            });
        }
        EXPECT_EQ(items.load(), 20 * 1000);
    }
}

}  // namespace
}  // namespace tessera::detail
