// The tools' operator new: every block of 2 MiB or more in a mapping of its own served in 2 MiB
// pages (tessera/large_page_allocator.h), the rest from malloc as before. Linked into
// tessera-render and tessera-view (CMake target tessera_large_page_new), not into the library:
// it is a program's choice, made here for the programs whose whole run is the measure.
//
// Why: a run reads a scene file, tinygltf copies its binary chunk, images are decoded and meshes
// converted, each into buffers of megabytes that are first touched once; on a virtual machine a
// first-touched 4 KiB page costs microseconds, and a 2 MiB one about the same as a small one
// (docs/performance.md, "Large pages for a tool's every large block").
#pragma once

namespace tessera::cli {

// False where the replacement is compiled out: under AddressSanitizer or ThreadSanitizer (which
// track operator new themselves), in the valgrind build (TESSERA_LARGE_PAGES=OFF), off Linux.
bool large_blocks_in_large_pages();

}  // namespace tessera::cli
