// The start-up ISA check. This file is compiled without any -m ISA flags (see CMakeLists.txt),
// so it runs on every x86-64 CPU even when the rest of the binary needs AVX-512.
#include <unistd.h>

#include <cstring>
#include <initializer_list>

#include "tessera/simd/isa.h"

extern "C" const int tessera_isa_guard = 1;

namespace tessera::simd {

Isa build_isa() {
#if TESSERA_SIMD_WIDTH >= 16
    return Isa::avx512;
#elif TESSERA_SIMD_WIDTH >= 8
    return Isa::avx2;
#elif TESSERA_SIMD_WIDTH >= 4
    return Isa::sse4;
#else
    return Isa::scalar;
#endif
}

const char* isa_name(Isa isa) {
    switch (isa) {
        case Isa::scalar:
            return "scalar";
        case Isa::sse4:
            return "SSE4.1";
        case Isa::avx2:
            return "AVX2+FMA";
        case Isa::avx512:
            return "AVX-512F";
    }
    return "unknown";
}

bool cpu_supports(Isa isa) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    switch (isa) {
        case Isa::scalar:
            return true;
        case Isa::sse4:
            return __builtin_cpu_supports("sse4.1");
        case Isa::avx2:
            return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
        case Isa::avx512:
            return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2") &&
                   __builtin_cpu_supports("fma");
    }
    return false;
#else
    return isa == Isa::scalar;
#endif
}

Isa best_cpu_isa() {
    for (Isa isa : {Isa::avx512, Isa::avx2, Isa::sse4})
        if (cpu_supports(isa)) return isa;
    return Isa::scalar;
}

namespace {

void write_stderr(const char* s) {
    ssize_t ignored = write(2, s, std::strlen(s));
    (void)ignored;
}

// Priority 101 is the earliest a program may use: it runs before ordinary static constructors,
// which in a binary built for AVX-512 may already contain AVX-512 instructions.
[[gnu::constructor(101)]] void check_isa_at_startup() {
    const Isa need = build_isa();
    if (cpu_supports(need)) return;
    write_stderr("tessera: this program was built for ");
    write_stderr(isa_name(need));
    write_stderr(", which this CPU does not support (it has ");
    write_stderr(isa_name(best_cpu_isa()));
    write_stderr("). Rebuild with -DTESSERA_SIMD=auto on this machine, or choose a lower level.\n");
    _exit(1);
}

}  // namespace
}  // namespace tessera::simd
