// Which instruction set the build was compiled for, and the start-up check that keeps a binary
// from dying with SIGILL on a CPU that lacks it.
//
// Linking the tessera library pulls in a constructor (compiled without any ISA flags) that runs
// before main and before other static constructors; on a CPU without the build's ISA it prints
// one line naming what is missing and exits with status 1.
#pragma once

namespace tessera::simd {

enum class Isa { scalar, sse4, avx2, avx512 };

// The ISA this build of Tessera was compiled for.
Isa build_isa();
const char* isa_name(Isa isa);
// Whether the CPU running this process can execute code built for `isa`.
bool cpu_supports(Isa isa);
// The best ISA the CPU running this process supports.
Isa best_cpu_isa();

}  // namespace tessera::simd

// Referenced from every translation unit that includes this header so that the static
// library's object holding the start-up check is always linked.
extern "C" const int tessera_isa_guard;
[[gnu::used]] static const int* const tessera_isa_guard_ref = &tessera_isa_guard;
