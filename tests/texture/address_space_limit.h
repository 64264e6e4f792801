// Allocation failure for real: a check run in a forked child whose address space is limited
// (RLIMIT_AS) to what it already maps plus a margin, so that one large allocation fails while
// the small ones of the code under test succeed. Sanitizer runtimes reserve terabytes of shadow
// address space and ignore the limit, so sanitizer builds skip these checks.
#pragma once

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define TESSERA_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TESSERA_TEST_SANITIZED 1
#endif

namespace tessera::test {

#ifdef TESSERA_TEST_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// Bytes of address space the process maps now (/proc/self/statm: size in pages).
inline size_t mapped_bytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long pages = 0;
    const int n = std::fscanf(f, "%lu", &pages);
    std::fclose(f);
    return n == 1 ? size_t(pages) * size_t(sysconf(_SC_PAGESIZE)) : 0;
}

// Runs `check` in a child limited to mapped_bytes() + margin of address space. `check`
// returns an empty string on success or what went wrong; the child's verdict becomes a test
// failure here. Call through TESSERA_SKIP_UNDER_SANITIZERS first.
inline void expect_in_limited_child(size_t margin_bytes,
                                    const std::function<std::string()>& check) {
    std::fflush(nullptr);
    int pipe_fds[2];
    ASSERT_EQ(pipe(pipe_fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        close(pipe_fds[0]);
#if defined(__GLIBC__)
        // Threads started in the child share the arenas it inherited instead of reserving new
        // ones (64 MiB of address space each): whether one would is a race between its threads,
        // and it made the margin too small now and then.
        mallopt(M_ARENA_MAX, 1);
#endif
        const rlimit limit{mapped_bytes() + margin_bytes, mapped_bytes() + margin_bytes};
        std::string verdict = setrlimit(RLIMIT_AS, &limit) == 0 ? check() : "setrlimit failed";
        if (write(pipe_fds[1], verdict.data(), verdict.size()) < 0) verdict = "write failed";
        _exit(verdict.empty() ? 0 : 1);
    }
    close(pipe_fds[1]);
    std::string verdict;
    char buffer[512];
    for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof buffer)) > 0;)
        verdict.append(buffer, size_t(n));
    close(pipe_fds[0]);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "the child died (signal " << WTERMSIG(status)
                                   << "): an allocation failure crashed instead of failing";
    EXPECT_EQ(WEXITSTATUS(status), 0) << verdict;
}

}  // namespace tessera::test

#define TESSERA_SKIP_UNDER_SANITIZERS()                                                       \
    do {                                                                                      \
        if (::tessera::test::kSanitized)                                                      \
            GTEST_SKIP() << "sanitizer runtimes ignore RLIMIT_AS (their shadow memory needs " \
                            "terabytes of address space)";                                    \
    } while (0)
