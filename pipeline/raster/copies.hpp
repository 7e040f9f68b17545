// The rasterizer's copies, one per instruction set (isa_v4.cpp, isa_v3.cpp, isa_base.cpp), and
// which of them this compiler builds: raster_tile (raster.cpp) picks the best the CPU runs.
#pragma once

#include <cstddef>

// The AVX-512 and AVX2 copies (x86-64-v4, -v3) are built in GCC target regions, without -march
// flags for the library; other compilers and CPUs build the baseline copy alone (CMake adds the
// same two files under the same condition).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SMASH_MULTI_ISA 1
#else
#define SMASH_MULTI_ISA 0
#endif

namespace smash::pipeline::detail {

struct ContextImpl;
struct Link;
struct ThreadScratch;
struct TileTarget;

// The tile's triangles in submission order into `target` (raster_tile prepared the scratch
// buffers): raster/rasterize.hpp, compiled once per copy.
using Rasterize = void(ContextImpl& c, const Link& l, int tile, size_t nchunks, ThreadScratch& s, int thread,
                       const TileTarget& target);
#if SMASH_MULTI_ISA
namespace isa_v4 {
Rasterize rasterize;
}
namespace isa_v3 {
Rasterize rasterize;
}
#endif
namespace isa_base {
Rasterize rasterize;
}

}  // namespace smash::pipeline::detail
