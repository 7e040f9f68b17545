// Depth floors: binning's bound below the depth a triangle can give any of its samples, kept in
// each bin entry with the regions of the tile its box covers, so that a tile whose depth buffer
// is nearer over those regions skips the triangle before reading its vertices
// (raster/hidden.hpp, TileJob::below_floor).
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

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

// The depth floors of 4 triangles t[i] (vertices t[i][0..2] in binning's order), each for the
// winding its unsnapped area gives (ccw: -1 where counter-clockwise; the rasterizer's order then
// runs t[i][0], t[i][1], t[i][2], else t[i][0], t[i][2], t[i][1]): binning keeps it where the
// snapped winding is the same, else no_floor. Only triangles of the `windings` (floor_ccw,
// floor_cw) get one; none of the 4 among them returns at once.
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
// magnitudes for this evaluation's own rounding; the clamp keeps the order. In floats, 4
// triangles at a time and without a division: binning does this for every triangle.
struct Floors {
    uint32_t floor[4];
    int32_t ccw[4];
};

inline Floors depth_floors(const Window* const (&t)[4][3], float zmin, float zmax, uint8_t windings) {
    typedef float f4 __attribute__((vector_size(16)));
    typedef int32_t i4 __attribute__((vector_size(16)));
    f4 x[3], y[3], z[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = f4{t[0][k]->x, t[1][k]->x, t[2][k]->x, t[3][k]->x};
        y[k] = f4{t[0][k]->y, t[1][k]->y, t[2][k]->y, t[3][k]->y};
        z[k] = f4{t[0][k]->z, t[1][k]->z, t[2][k]->z, t[3][k]->z};
    }
    const auto abs = [](f4 v) { return reinterpret_cast<f4>(reinterpret_cast<i4>(v) & 0x7fffffff); };
    const auto lesser = [](f4 u, f4 v) { return v < u ? v : u; };
    const auto greater = [](f4 u, f4 v) { return u < v ? v : u; };
    const f4 ax = x[1] - x[0], ay = y[1] - y[0], bx = x[2] - x[0], by = y[2] - y[0], cx = x[2] - x[1], cy = y[2] - y[1];
    const f4 u = ax * by, v = bx * ay, signed_area = u - v, area = abs(signed_area);
    const i4 ccw = signed_area > 0;
    const i4 wanted = ((windings & floor_ccw) ? ccw : i4{}) | ((windings & floor_cw) ? signed_area < 0 : i4{});
    Floors r{};
    std::memcpy(r.ccw, &ccw, sizeof ccw);
    if (!(wanted[0] | wanted[1] | wanted[2] | wanted[3])) return r;
    const f4 w = greater(x[0], greater(x[1], x[2])) - lesser(x[0], lesser(x[1], x[2])) + 14;
    const f4 h = greater(y[0], greater(y[1], y[2])) - lesser(y[0], lesser(y[1], y[2])) + 14;
    const f4 reach = greater(greater(abs(cy) * w + abs(cx) * h, abs(by) * w + abs(bx) * h), abs(ay) * w + abs(ax) * h);
    const f4 lo = lesser(z[0], lesser(z[1], z[2]));
    const f4 spread = (z[0] - lo) + (z[1] - lo) + (z[2] - lo), d = abs(z[1] - z[0]) + abs(z[2] - z[0]);
    f4 f = lo - (spread * 0x1p-5f + 0x1p-17f * (abs(z[0]) + abs(lo) + 132 * d));
    f = lesser(greater(f, f4{} + zmin), f4{} + zmax);
    // The set-up keeps these planes only where the unsnapped area is positive (in its order):
    // here, clearly so. A range below 0 has none (the range is clamped to [0, 1]).
    const i4 ok = wanted & (area > 0x1p-10f * (abs(u) + abs(v))) & (reach <= 63 * area) & (f >= 0);
    i4 steps = __builtin_convertvector(f * 0x1p20f, i4);  // rounded down (f >= 0)
    steps = steps < (1 << floor_steps) - 1 ? steps : i4{} + ((1 << floor_steps) - 1);
    const i4 bits = ok ? steps << 12 : i4{} + int32_t(no_floor);
    std::memcpy(r.floor, &bits, sizeof bits);
    return r;
}

// One triangle's floor and the winding it holds for (depth_floors' lane 0).
struct Floor {
    uint32_t floor;
    bool ccw;
};
inline Floor depth_floor(const Window& a, const Window& b, const Window& d, float zmin, float zmax, uint8_t windings) {
    const Window* const t[4][3] = {{&a, &b, &d}, {&a, &b, &d}, {&a, &b, &d}, {&a, &b, &d}};
    const Floors f = depth_floors(t, zmin, zmax, windings);
    return {f.floor[0], f.ccw[0] != 0};
}

}  // namespace smash::pipeline::detail
