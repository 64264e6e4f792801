// A shader's kernels for every instruction set, so that one binary runs on any x86-64 and uses
// the widest lanes its CPU has.
//
// Without this, Pipeline::draw runs a shader with the kernels compiled in the unit that calls it,
// for that unit's flags (lanes.h). To have all of them:
//
//   // my_shader.h, seen by every unit that draws with it
//   struct MyShader { ... };
//   TESSERA_DECLARE_SHADER_KERNELS(MyShader)
//
//   // my_shader_kernels.cpp, given to tessera_add_shaders(my_target my_shader_kernels.cpp)
//   #include "my_shader.h"
//   TESSERA_DEFINE_SHADER_KERNELS(MyShader)
//
// tessera_add_shaders (cmake/TesseraShaders.cmake) compiles the file once per ISA (scalar, sse4,
// avx2, avx512); each compile defines that ISA's kernels, and Pipeline::draw picks the ones of
// Pipeline::isa(). Both macros go at global scope and take the shader's type, template
// arguments included (TESSERA_DECLARE_SHADER_KERNELS(LitShader<true, false>)).
#pragma once

#include "tessera/kernel/shader_kernels.h"

namespace tessera::detail {

// Specialised by TESSERA_DECLARE_SHADER_KERNELS for shaders with kernels for every ISA.
template <class S>
struct IsaKernels {
    static constexpr bool declared = false;
};

}  // namespace tessera::detail

#define TESSERA_DECLARE_SHADER_KERNELS(...)                                   \
    template <>                                                               \
    struct tessera::detail::IsaKernels<__VA_ARGS__> {                         \
        static constexpr bool declared = true;                                \
        static const ::tessera::detail::ShaderKernels& lanes1();              \
        static const ::tessera::detail::ShaderKernels& lanes4();              \
        static const ::tessera::detail::ShaderKernels& lanes8();              \
        static const ::tessera::detail::ShaderKernels& lanes16();             \
        static const ::tessera::detail::ShaderKernels& for_lanes(int lanes) { \
            return lanes >= 16  ? lanes16()                                   \
                   : lanes >= 8 ? lanes8()                                    \
                   : lanes >= 4 ? lanes4()                                    \
                                : lanes1();                                   \
        }                                                                     \
    };

// The kernels of the lane width this unit is compiled for (TESSERA_KERNEL_ENTRY, lanes.h), and
// those of the wider entries whose instruction set the build leaves out (TESSERA_SHADER_ISAS,
// cmake/TesseraShaders.cmake), which then run these.
#define TESSERA_DEFINE_SHADER_KERNELS(...)                                 \
    TESSERA_DEFINE_SHADER_KERNELS_ENTRY(TESSERA_KERNEL_ENTRY, __VA_ARGS__) \
    TESSERA_ALSO_FOR_LANES4(__VA_ARGS__)                                   \
    TESSERA_ALSO_FOR_LANES8(__VA_ARGS__)                                   \
    TESSERA_ALSO_FOR_LANES16(__VA_ARGS__)

#define TESSERA_DEFINE_SHADER_KERNELS_ENTRY(entry, ...)                                         \
    const ::tessera::detail::ShaderKernels& tessera::detail::IsaKernels<__VA_ARGS__>::entry() { \
        static_assert(::tessera::detail::IsaKernels<__VA_ARGS__>::declared,                     \
                      "TESSERA_DECLARE_SHADER_KERNELS must come before");                       \
        return ::tessera::detail::kShaderKernels<__VA_ARGS__>;                                  \
    }

#ifdef TESSERA_KERNELS_ALSO_FOR_LANES4
#define TESSERA_ALSO_FOR_LANES4(...) TESSERA_DEFINE_SHADER_KERNELS_ENTRY(lanes4, __VA_ARGS__)
#else
#define TESSERA_ALSO_FOR_LANES4(...)
#endif
#ifdef TESSERA_KERNELS_ALSO_FOR_LANES8
#define TESSERA_ALSO_FOR_LANES8(...) TESSERA_DEFINE_SHADER_KERNELS_ENTRY(lanes8, __VA_ARGS__)
#else
#define TESSERA_ALSO_FOR_LANES8(...)
#endif
#ifdef TESSERA_KERNELS_ALSO_FOR_LANES16
#define TESSERA_ALSO_FOR_LANES16(...) TESSERA_DEFINE_SHADER_KERNELS_ENTRY(lanes16, __VA_ARGS__)
#else
#define TESSERA_ALSO_FOR_LANES16(...)
#endif
