// Depth floors: binning's bound below the depth a triangle can give any of its samples, kept in
// each bin entry with the regions of the tile its box covers, so that a tile whose depth buffer
// is nearer over those regions skips the triangle before reading its vertices
// (raster/hidden.hpp, TileJob::below_floor).
#pragma once

#include <algorithm>
#include <cstdint>

#include "context_impl.hpp"

namespace smash::pipeline::detail {

// A floor's low 12 bits: the regions of the tile (an 8x8 grid, RegionGrid) its triangle's box
// covers there, columns rx0..rx1 and rows ry0..ry1, 3 bits each; above them the floor in units of
// 2^-20 of the depth range [0, 1], rounded down. A floor of 0 (no_floor) hides nothing.
inline constexpr uint32_t floor_region_bits = 0xfffu, no_floor = 0;
// The windings whose triangles get floors (ContextImpl::floors): counter-clockwise, clockwise.
inline constexpr uint8_t floor_ccw = 1, floor_cw = 2;
inline constexpr int floor_steps = 20;

inline float floor_depth(uint32_t floor) { return float(floor >> 12) * 0x1p-20f; }
inline uint32_t floor_regions(int rx0, int rx1, int ry0, int ry1) {
    return uint32_t(rx0 | rx1 << 3 | ry0 << 6 | ry1 << 9);
}

// The tile's regions: squares of 2^bits pixels, at most 8 a side (T <= 8 << bits).
struct RegionGrid {
    int bits;
    explicit RegionGrid(int tile_size) : bits(0) {
        while ((8 << bits) < tile_size) ++bits;
    }
    // The regions of the box [x0, x1] x [y0, y1] inside the tile whose first pixel is (tx, ty).
    uint32_t of(int x0, int x1, int y0, int y1, int tx, int ty, int T) const {
        return floor_regions((std::max(x0, tx) - tx) >> bits, (std::min(x1, tx + T - 1) - tx) >> bits,
                             (std::max(y0, ty) - ty) >> bits, (std::min(y1, ty + T - 1) - ty) >> bits);
    }
};

// How binning's depth floors (raster/binning.hpp: depth_floors) bound a triangle's depths.
//
// The rasterizer computes a sample's depth as z0 + m1 (z1 - z0) + m2 (z2 - z0) in floats, m_i its
// barycentric plane (set up in doubles from the unsnapped vertices, raster/setup.hpp) at a block's
// anchor up to 3 pixels before the triangle's pixel box, plus lane offsets up to 7 pixels on (and
// a sample's offset), then clamps it to the depth range [zmin, zmax]. Such points lie within
// w = 14 pixels more than the vertices' extent in x of every vertex (h: in y), so there
// |m_i| <= 1 + q, q = max_i (|dy_i| w + |dx_i| h) / area. The floor is kept where q <= 64 (63
// here, for this evaluation's rounding: differences of the vertices' floats are exact to 2^-23,
// and the area, checked against its products, to 2^-12), which small triangles are. Then the
// float evaluation is within 2^-20 (|z0| + (q + 1) (|d1| + |d2|)) of the plane's value. The
// plane's value at a covered sample: samples are covered by the snapped triangle, whose points lie
// within 1/512 pixel (each coordinate) of the unsnapped one, where each m_i >= 0; so m_i >=
// -|grad m_i|_1 / 512 >= -q / (14 * 512) > -2^-6, and the depth there is at least the vertices'
// least less 2^-6 times their spread above it. Below: twice those margins, and 2^-17 of the
// magnitudes for this evaluation's own rounding; the clamp keeps the order. In floats, 8
// triangles at a time and without a division: binning does this for every triangle.
}  // namespace smash::pipeline::detail
