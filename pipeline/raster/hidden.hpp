// The hidden-triangle test (ContextOptions::skip_hidden): a bound below the depth a triangle
// gives any pixel of its box, and whether the depth buffer is nearer than it over the whole box.
#pragma once

#include <algorithm>
#include <cstring>
#include <limits>

#include "depth_floor.hpp"
#include "simd.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// A lower bound of the depth the triangles of lanes 4h .. 4h+3 give any pixel of their boxes:
// the rasterizer computes z0 + m1 (z1 - z0) + m2 (z2 - z0) in floats, with m_i = the plane at a
// block's first pixel (within 3 pixels of the box) plus lane offsets, then clamps it to the depth
// range. That is an affine function of the pixel centre, least at a corner of the box; the bound
// takes it in doubles at that corner, less 2^-19 of the magnitudes its float evaluation rounds
// (16 times the few roundings it has), clamped like the depth, then rounded down to a float.
// NaN (a degenerate plane) gives -inf: no bound. Multisampled, the depth at a sample is the same
// evaluation at the sample's position, so the box is grown by the pattern's reach (every
// sample position of its pixels).
SMASH_INLINE void TileJob::depth_bound(SetupGroup& g, int h) const {
    const auto load = [h](const double* p) SMASH_INLINE_LAMBDA {
        f64x4 v;
        std::memcpy(&v, p + 4 * h, sizeof v);
        return v;
    };
    // Multisampled: the box of its samples, up to `reach` past the pixel centres (exact in double).
    const double r = double(pattern.reach) / subpixel;
    const f64x4 x0 = to_f64(g.px0 + 4 * h) + (0.5 - r), x1 = to_f64(g.px1 + 4 * h) + (0.5 + r);
    const f64x4 y0 = to_f64(g.py0 + 4 * h) + (0.5 - r), y1 = to_f64(g.py1 + 4 * h) + (0.5 + r);
    const f64x4 cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), hx = 0.5 * (x1 - x0), hy = 0.5 * (y1 - y0);
    const f64x4 z0 = to_f64(g.z[0] + 4 * h), d1 = to_f64(g.z[1] + 4 * h) - z0, d2 = to_f64(g.z[2] + 4 * h) - z0;
    f64x4 zx = f64x4{}, zy = f64x4{}, zc = z0, err = vabs(z0);
    for (int i = 1; i < 3; ++i) {
        const f64x4 pa = load(g.pa[i]), pb = load(g.pb[i]), pc = load(g.pc[i]), d = i == 1 ? d1 : d2;
        zx += pa * d, zy += pb * d, zc += pc * d;
        // |m_i| over the box grown by 3 pixels, plus its lane offsets
        const f64x4 m = vabs(pa * cx + pb * cy + pc) + vabs(pa) * (hx + 3) + vabs(pb) * (hy + 3) + 1;
        err += vabs(d) * m;
    }
    f64x4 lo = zc + (zx > 0 ? zx * x0 : zx * x1) + (zy > 0 ? zy * y0 : zy * y1) - err * 0x1p-19;
    const double zmin = std::min(c.depth_near, c.depth_far), zmax = std::max(c.depth_near, c.depth_far);
    lo = lo < zmin ? f64x4{} + zmin : lo;
    lo = zmax < lo ? f64x4{} + zmax : lo;
    lo = lo == lo ? lo : f64x4{} - __builtin_inf();
    f32x4 f = __builtin_convertvector(lo, f32x4);
    // One float step down where rounding went up (the bound is >= 0 or -inf here).
    const i64x4 up = __builtin_convertvector(f, f64x4) > lo;
    const u32x4 up32 = __builtin_convertvector(up, u32x4);
    f = reinterpret_cast<f32x4>(reinterpret_cast<u32x4>(f) + up32);
    std::memcpy(g.zlo + 4 * h, &f, sizeof f);
}

// Whether the depth buffer is nearer than zlo at every pixel of the box (Less, or LEqual): then no
// fragment there passes the early test. Rows 8 pixels at a time, the loads inside the tile (at
// least 8 pixels wide). Multisampled: at every sample of every pixel of the box (the early test
// is per sample).
SMASH_INLINE bool TileJob::hidden(int px0, int px1, int py0, int py1, float zlo) const {
    constexpr i32x8 iota = {0, 1, 2, 3, 4, 5, 6, 7};
    // A back face after the front faces may win a tie (TileJob::break_ties): it is hidden only
    // where the buffer is strictly nearer.
    const bool less = c.func == DepthFunc::Less && !back_pass;
    const int last = tx1 - 7;
    const size_t stride = target.depth_stride;
    const int S = pattern.count;
    for (int x = px0; x <= px1; x += 8) {
        const int at = std::min(x, last);
        const i32x8 col = at + iota, in = (col >= x) & (col <= px1);
        i32x8 open = i32x8{};
        if (S == 1) {
            const float* p = depth(at, py0);
            for (int y = py0; y <= py1; ++y, p += stride) {
                const f32x8 d = load8(p);
                open |= less ? d > zlo : d >= zlo;
            }
        } else {  // a pixel row is S sample rows, one after another
            const float* p = target.sample_depth + target.sample_at(at - tx0, py0 - ty0, 0, S);
            for (int y = (py1 - py0 + 1) * S; y > 0; --y, p += target.sample_stride) {
                const f32x8 d = load8(p);
                open |= less ? d > zlo : d >= zlo;
            }
        }
        if (negative_lanes(open & in)) return false;
    }
    return true;
}

// The depth buffer's greatest value over each region of the tile (RegionGrid; multisampled, over
// their samples), as row ranges in `most`. A NaN depth fails every test: it counts as nearest.
// Under Less and LEqual depth only falls, so these stay at or above the buffer while the tile is
// drawn.
void TileJob::region_depths() {
    const int bits = RegionGrid(c.fb.tile_size()).bits, S = pattern.count;
    const int w = tx1 - tx0 + 1, h = ty1 - ty0 + 1, cols = ((w - 1) >> bits) + 1, rows = ((h - 1) >> bits) + 1;
    constexpr float nearest = -std::numeric_limits<float>::infinity();
    alignas(64) float col[1024];  // each column's greatest (tiles are at most 1024 wide)
    for (int ry = 0; ry < rows; ++ry) {
        std::fill(col, col + w, nearest);
        for (int y = ry << bits; y < std::min(h, (ry + 1) << bits); ++y)
            for (int k = 0; k < S; ++k) {
                const float* p = S == 1 ? target.depth + size_t(y) * target.depth_stride
                                        : target.sample_depth + target.sample_at(0, y, k, S);
                for (int x = 0; x < w; ++x) col[x] = p[x] > col[x] ? p[x] : col[x];
            }
        float region[8];
        for (int rx = 0; rx < cols; ++rx) {
            float m = nearest;
            for (int x = rx << bits; x < std::min(w, (rx + 1) << bits); ++x) m = std::max(m, col[x]);
            region[rx] = m;
        }
        for (int a = 0; a < cols; ++a) {
            float m = nearest;
            for (int b = a; b < cols; ++b) most[ry][a][b] = m = std::max(m, region[b]);
        }
    }
}

// Whether no fragment of a triangle with this floor (its regions in the tile) passes the early
// test: the depth buffer is nearer than the floor over its regions (or as near, with Less, but for
// a back face after the front ones, which may win a tie: TileJob::break_ties). A floor of 0
// (no_floor): no.
SMASH_INLINE bool TileJob::below_floor(uint32_t floor) const {
    if (floor < (1u << 12)) return false;  // no_floor, whatever its regions
    const int rx0 = floor & 7, rx1 = floor >> 3 & 7, ry0 = floor >> 6 & 7, ry1 = floor >> 9 & 7;
    float m = most[ry0][rx0][rx1];
    for (int ry = ry0 + 1; ry <= ry1; ++ry) m = std::max(m, most[ry][rx0][rx1]);
    const float z = floor_depth(floor);
    return c.func == DepthFunc::Less && !back_pass ? m <= z : m < z;
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
