// Independent jobs on several threads, for the tools' load-time work (decoding a scene's images,
// building their textures): job(i) for every i in [0, count), each exactly once, on up to
// `threads` threads (0: the machine's hardware threads, at most 8), the calling thread among
// them. Returns when all are done. `job` must not throw; results go to slots indexed by i, so
// that what a caller builds from them does not depend on the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace tessera::scene {

template <class Job>
void parallel_for(size_t count, int threads, const Job& job) {
    if (threads <= 0) threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
    std::atomic<size_t> next{0};
    const auto work = [&] {
        for (size_t i; (i = next.fetch_add(1)) < count;) job(i);
    };
    std::vector<std::thread> helpers;
    try {
        for (size_t t = 1; t < std::min(size_t(threads), count); ++t) helpers.emplace_back(work);
    } catch (const std::exception&) {
        // No more threads to be had: the ones started (and this one) do the rest.
    }
    work();
    for (std::thread& t : helpers) t.join();
}

}  // namespace tessera::scene
