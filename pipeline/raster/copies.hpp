// The copies of binning and the rasterizer, one per instruction set (isa_v4.cpp, isa_v3.cpp,
// isa_base.cpp), and which of them this compiler builds: raster_copy (raster.cpp) picks the best
// the CPU runs.
#pragma once

#include <cstddef>
#include <cstdint>

// The AVX-512 and AVX2 copies (x86-64-v4, -v3) are built in GCC target regions, without -march
// flags for the library; other compilers and CPUs build the baseline copy alone (CMake adds the
// same two files under the same condition).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SMASH_MULTI_ISA 1
#else
#define SMASH_MULTI_ISA 0
#endif

namespace smash::pipeline {
enum class Primitive : uint8_t;
}

namespace smash::pipeline::detail {

struct ContextImpl;
struct Link;
struct ThreadScratch;
struct TileTarget;
struct WindowTransform;
struct Chunk;

// The tile's triangles in submission order into `target` (raster_tile prepared the scratch
// buffers): raster/rasterize.hpp, compiled once per copy.
using Rasterize = void(ContextImpl& c, const Link& l, int tile, size_t nchunks, ThreadScratch& s, int thread,
                       const TileTarget& target);
// The vertex stage's words to AoS: out[i * words + k] = rows[k][i] for vertices i < count
// (raster/packets.hpp, compiled once per copy).
using RowsToPackets = void(const float* const* rows, int words, size_t count, float* out);
// A vertex array's components to SoA rows: out[k * row + i] = in[i * stride + k] for components
// k < size and vertices i < count, reading no float past the last vertex's last component
// (raster/packets.hpp, compiled once per copy).
using PacketsToRows = void(const float* in, size_t stride, int size, size_t count, float* out, size_t row);
// Triangles [first_tri, first_tri + ntris) of the draw (indices from `base`, or none) assembled, clipped, culled and
// binned into `chunk` (raster/binning.hpp, compiled once per copy).
using SetupTriangles = void(ContextImpl& c, const Link& l, const WindowTransform& wt, Chunk& chunk, Primitive mode,
                            size_t first_tri, size_t ntris, size_t base, const uint32_t* indices);
#if SMASH_MULTI_ISA
namespace isa_v4 {
Rasterize rasterize;
RowsToPackets rows_to_packets;
PacketsToRows packets_to_rows;
SetupTriangles setup_triangles;
}  // namespace isa_v4
namespace isa_v3 {
Rasterize rasterize;
RowsToPackets rows_to_packets;
PacketsToRows packets_to_rows;
SetupTriangles setup_triangles;
}  // namespace isa_v3
#endif
namespace isa_base {
Rasterize rasterize;
RowsToPackets rows_to_packets;
PacketsToRows packets_to_rows;
SetupTriangles setup_triangles;
}  // namespace isa_base

// The copy the CPU runs best (raster.cpp); SMASH_RASTER_ISA=base or v3 caps it (a test knob: the
// suite runs once more on the baseline copy, which AVX2 machines never pick).
struct RasterCopy {
    Rasterize* rasterize;
    RowsToPackets* rows_to_packets;
    PacketsToRows* packets_to_rows;
    SetupTriangles* setup_triangles;
};
const RasterCopy& raster_copy();

}  // namespace smash::pipeline::detail
