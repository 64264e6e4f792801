// What the CPU running the process can execute, for Pipeline::create's choice of kernels. This
// file, like the whole library but its kernels, is compiled for baseline x86-64.
#include <cstring>
#include <initializer_list>

#include "tessera/simd/isa.h"

namespace tessera::simd {

int isa_lanes(Isa isa) {
    switch (isa) {
        case Isa::scalar:
            return 1;
        case Isa::sse4:
            return 4;
        case Isa::avx2:
            return 8;
        case Isa::avx512:
            return 16;
    }
    return 1;
}

const char* isa_name(Isa isa) {
    switch (isa) {
        case Isa::scalar:
            return "scalar";
        case Isa::sse4:
            return "sse4";
        case Isa::avx2:
            return "avx2";
        case Isa::avx512:
            return "avx512";
    }
    return "unknown";
}

bool parse_isa(const char* name, Isa& isa) {
    for (Isa candidate : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        if (std::strcmp(name, isa_name(candidate)) == 0) {
            isa = candidate;
            return true;
        }
    }
    return false;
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
            return __builtin_cpu_supports("sse4.1") && __builtin_cpu_supports("avx2") &&
                   __builtin_cpu_supports("fma");
        case Isa::avx512:
            return __builtin_cpu_supports("sse4.1") && __builtin_cpu_supports("avx2") &&
                   __builtin_cpu_supports("fma") && __builtin_cpu_supports("avx512f");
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

}  // namespace tessera::simd
