// Instruction sets the kernels are compiled for, and what the CPU running the process has.
#pragma once

namespace tessera::simd {

// In increasing order: a CPU with one has all those before it.
enum class Isa { scalar, sse4, avx2, avx512 };

// Lanes of the kernels for `isa`: 1, 4, 8 or 16.
int isa_lanes(Isa isa);
// "scalar", "sse4", "avx2", "avx512": the names TESSERA_ISA and --stats use.
const char* isa_name(Isa isa);
// Whether the CPU running this process can execute code built for `isa`.
bool cpu_supports(Isa isa);
// The best ISA the CPU running this process supports.
Isa best_cpu_isa();
// Reads an ISA's name (as isa_name spells it); false for anything else.
bool parse_isa(const char* name, Isa& isa);

}  // namespace tessera::simd
