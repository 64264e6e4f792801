// Compiling a region of code for an instruction set whatever the unit's flags: GCC's
// push_options/target pragmas, or clang's attribute push, which has the same effect.
#pragma once

#define TESSERA_PRAGMA(x) _Pragma(#x)
#if defined(__clang__)
#define TESSERA_TARGET_PUSH(isa) \
    TESSERA_PRAGMA(clang attribute push(__attribute__((target(isa))), apply_to = function))
#define TESSERA_TARGET_POP() TESSERA_PRAGMA(clang attribute pop)
#else
#define TESSERA_TARGET_PUSH(isa) TESSERA_PRAGMA(GCC push_options) TESSERA_PRAGMA(GCC target(isa))
#define TESSERA_TARGET_POP() TESSERA_PRAGMA(GCC pop_options)
#endif
