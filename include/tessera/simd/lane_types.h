// The lane types, declared for every width; each width is defined in its own header.
#pragma once

namespace tessera::simd {

template <int N>
struct Float;  // N floats, one per lane
template <int N>
struct Int;  // N 32-bit signed integers, one per lane
template <int N>
struct Mask;  // N booleans, one per lane; lane i is bit i of bits()

}  // namespace tessera::simd
