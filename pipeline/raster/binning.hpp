// Primitive assembly, homogeneous clipping, culling and binning into screen tiles, once per copy
// (raster/copies.hpp: SetupTriangles).
#pragma once

#include <algorithm>

#include "context_impl.hpp"
#include "copies.hpp"
#include "depth_floor.hpp"
#include "simd.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {

namespace {

struct Scissor {
    int x0, y0, x1, y1;  // inclusive pixel range: the viewport inside the framebuffer
    // p / tile size for a pixel coordinate p in [0, 65536): (p * tile_inv) >> 32, exact because
    // the fraction p / T never comes within 2^-16 of 1 (T <= 1024). A division per box corner
    // cost more than the rest of binning.
    uint64_t tile_inv;
    int tile(int64_t p) const { return int((uint64_t(p) * tile_inv) >> 32); }
    int32_t reach;  // multisampled: how far (sub-pixel units) a sample lies past its pixel centre
    int T;
    RegionGrid regions;
    uint8_t floors;    // ContextImpl::floors: the windings whose entries get depth floors
    float zmin, zmax;  // the depth range
};

Scissor scissor(const ContextImpl& c) {
    const uint64_t T = uint64_t(c.fb.tile_size());
    return {std::max(c.vp[0], 0),
            std::max(c.vp[1], 0),
            std::min(c.vp[0] + c.vp[2], c.fb.width()) - 1,
            std::min(c.vp[1] + c.vp[3], c.fb.height()) - 1,
            ((uint64_t(1) << 32) + T - 1) / T,
            c.pattern.reach,
            int(T),
            RegionGrid(int(T)),
            c.floors,
            std::min(c.depth_near, c.depth_far),
            std::max(c.depth_near, c.depth_far)};
}

// What binning drops and keeps, counted in registers while a chunk is set up (Stats in memory
// cost a load and a store per count) and added to the chunk's Stats at its end.
struct BinCounts {
    uint64_t zero_area = 0, culled = 0, no_samples = 0, offscreen = 0, binned = 0, entries = 0;
    void add_to(Stats& st) const {
        st.triangles_zero_area += zero_area, st.triangles_culled += culled, st.triangles_no_samples += no_samples;
        st.triangles_offscreen += offscreen, st.triangles_binned += binned, st.bin_entries += entries;
    }
};

// Which windings face culling drops: counter-clockwise ones (ccw), clockwise ones (cw).
struct Culling {
    bool ccw, cw;
};

Culling culling(const ContextImpl& c) {
    const bool front = c.cull == CullMode::Front || c.cull == CullMode::FrontAndBack;
    const bool back = c.cull == CullMode::Back || c.cull == CullMode::FrontAndBack;
    return {c.front_ccw ? front : back, c.front_ccw ? back : front};
}

// The depth floors (depth_floor.hpp) of 8 triangles, lane i triangle i with vertices x[k], y[k],
// z[k] in binning's order, each for the winding its unsnapped area gives (`ccw`: -1 where
// counter-clockwise; the rasterizer's order then runs vertices 0, 1, 2, else 0, 2, 1): binning
// keeps it where the snapped winding is the same, else no_floor. Only triangles of the
// `windings` (floor_ccw, floor_cw) get one; none of the 8 among them returns at once.
struct Floors8 {
    i32x8 floor, ccw;
};
SMASH_INLINE Floors8 depth_floors(const f32x8 (&x)[3], const f32x8 (&y)[3], const f32x8 (&z)[3], float zmin, float zmax,
                                  uint8_t windings) {
    const auto abs = [](f32x8 v) SMASH_INLINE_LAMBDA {
        return reinterpret_cast<f32x8>(reinterpret_cast<i32x8>(v) & 0x7fffffff);
    };
    const auto lesser = [](f32x8 u, f32x8 v) SMASH_INLINE_LAMBDA { return v < u ? v : u; };
    const auto greater = [](f32x8 u, f32x8 v) SMASH_INLINE_LAMBDA { return u < v ? v : u; };
    const f32x8 ax = x[1] - x[0], ay = y[1] - y[0], bx = x[2] - x[0], by = y[2] - y[0], cx = x[2] - x[1];
    const f32x8 cy = y[2] - y[1], u = ax * by, v = bx * ay, signed_area = u - v, area = abs(signed_area);
    const i32x8 ccw = signed_area > 0;
    const i32x8 wanted = ((windings & floor_ccw) ? ccw : i32x8{}) | ((windings & floor_cw) ? signed_area < 0 : i32x8{});
    if (negative_lanes(wanted) == 0) return {i32x8{} + int32_t(no_floor), ccw};
    const f32x8 w = greater(x[0], greater(x[1], x[2])) - lesser(x[0], lesser(x[1], x[2])) + 14;
    const f32x8 h = greater(y[0], greater(y[1], y[2])) - lesser(y[0], lesser(y[1], y[2])) + 14;
    const f32x8 reach =
        greater(greater(abs(cy) * w + abs(cx) * h, abs(by) * w + abs(bx) * h), abs(ay) * w + abs(ax) * h);
    const f32x8 lo = lesser(z[0], lesser(z[1], z[2]));
    const f32x8 spread = (z[0] - lo) + (z[1] - lo) + (z[2] - lo), d = abs(z[1] - z[0]) + abs(z[2] - z[0]);
    f32x8 f = lo - (spread * 0x1p-5f + 0x1p-17f * (abs(z[0]) + abs(lo) + 132 * d));
    f = lesser(greater(f, f32x8{} + zmin), f32x8{} + zmax);
    // The set-up keeps these planes only where the unsnapped area is positive (in its order):
    // here, clearly so. A range below 0 has none (the range is clamped to [0, 1]).
    const i32x8 ok = wanted & (area > 0x1p-10f * (abs(u) + abs(v))) & (reach <= 63 * area) & (f >= 0);
    // Rounded down where ok (f >= 0); lanes not ok may hold anything (NaN), so they convert from 0.
    i32x8 steps = __builtin_convertvector((ok ? f : f32x8{}) * 0x1p20f, i32x8);
    steps = steps < (1 << floor_steps) - 1 ? steps : i32x8{} + ((1 << floor_steps) - 1);
    return {ok ? steps << 12 : i32x8{} + int32_t(no_floor), ccw};
}

// One triangle's floor and the winding it holds for (depth_floors' lane 0).
struct Floor {
    uint32_t floor;
    bool ccw;
};
SMASH_INLINE Floor depth_floor(const Window& a, const Window& b, const Window& d, float zmin, float zmax,
                               uint8_t windings) {
    const f32x8 x[3] = {splat8(a.x), splat8(b.x), splat8(d.x)}, y[3] = {splat8(a.y), splat8(b.y), splat8(d.y)};
    const f32x8 z[3] = {splat8(a.z), splat8(b.z), splat8(d.z)};
    const Floors8 f = depth_floors(x, y, z, zmin, zmax, windings);
    return {uint32_t(f.floor[0]), f.ccw[0] != 0};
}

// Appends a bin entry to a tile's bin.
SMASH_INLINE void add_entry(Chunk& ch, uint32_t tile, Binned b) {
    auto& bin = ch.bins[tile];
    if (bin.empty()) ch.used_tiles.push_back(tile);
    bin.push_back(b);
}
// Appends a triangle's entry to the bins of the tiles its pixel box [px0, px1] x [py0, py1] (inside
// the scissor rectangle) touches, with its floor and the regions the box covers in each (none
// where there is no floor). Returns the count of tiles.
SMASH_INLINE uint64_t append(const ContextImpl& c, Chunk& ch, const Scissor& sc, uint32_t entry, uint32_t floor,
                             int32_t px0, int32_t px1, int32_t py0, int32_t py1) {
    const int tx = c.fb.tiles_x();
    const int tx0 = sc.tile(px0), tx1 = sc.tile(px1), ty0 = sc.tile(py0), ty1 = sc.tile(py1);
    for (int y = ty0; y <= ty1; ++y)
        for (int x = tx0; x <= tx1; ++x)
            add_entry(ch, uint32_t(y * tx + x),
                      {entry, floor ? floor | sc.regions.of(px0, px1, py0, py1, x * sc.T, y * sc.T, sc.T) : no_floor});
    return uint64_t((tx1 - tx0 + 1) * (ty1 - ty0 + 1));
}

// Sets up one triangle in window coordinates and appends it to the bins of the tiles its
// bounding box touches. Drops zero-area, culled and sample-free triangles (counted). `number`:
// its number in the draw's index list, or bin_listed to keep its vertices r0..r2 in the chunk.
// `floor_for`: its depth floor (depth_floor.hpp), kept where its snapped winding is the one
// the floor holds for (`floor_ccw`).
SMASH_INLINE void bin(ContextImpl& c, Chunk& ch, const Scissor& sc, Culling cull, BinCounts& n, uint32_t number,
                      uint32_t r0, uint32_t r1, uint32_t r2, const Window& a, const Window& b, const Window& d,
                      uint32_t floor_for, bool floor_ccw) {
    const int64_t area =
        (int64_t(b.fx) - a.fx) * (int64_t(d.fy) - a.fy) - (int64_t(d.fx) - a.fx) * (int64_t(b.fy) - a.fy);
    if (area == 0) {
        ++n.zero_area;
        return;
    }
    const bool ccw = area > 0;
    if (ccw ? cull.ccw : cull.cw) {
        ++n.culled;
        return;
    }
    // Pixels whose centre (x + 1/2, y + 1/2), or with multisampling a sample, can lie inside the
    // box (fixed point within the guard band, 2^27: int32).
    const int32_t half = subpixel / 2 + sc.reach, back = subpixel / 2 - sc.reach;
    const int32_t minx = std::min(a.fx, std::min(b.fx, d.fx)), maxx = std::max(a.fx, std::max(b.fx, d.fx));
    const int32_t miny = std::min(a.fy, std::min(b.fy, d.fy)), maxy = std::max(a.fy, std::max(b.fy, d.fy));
    int32_t px0 = (minx - half + subpixel - 1) >> subpixel_bits, px1 = (maxx - back) >> subpixel_bits;
    int32_t py0 = (miny - half + subpixel - 1) >> subpixel_bits, py1 = (maxy - back) >> subpixel_bits;
    if (px0 > px1 || py0 > py1) {
        ++n.no_samples;
        return;
    }
    const uint32_t floor = floor_ccw == ccw ? floor_for : no_floor;
    px0 = std::max(px0, sc.x0), px1 = std::min(px1, sc.x1);
    py0 = std::max(py0, sc.y0), py1 = std::min(py1, sc.y1);
    if (px0 > px1 || py0 > py1) {
        ++n.offscreen;
        return;
    }
    uint32_t entry;
    if (number & bin_listed) {
        entry = bin_listed | uint32_t(ch.tris.size()) | (ccw ? 0 : bin_swapped);
        ch.tris.push_back(ccw ? Tri{{r0, r1, r2}} : Tri{{r0, r2, r1}});
    } else {
        entry = number | (ccw ? 0 : bin_swapped);
    }
    n.entries += append(c, ch, sc, entry, floor, px0, px1, py0, py1);
    ++n.binned;
}

// Sutherland-Hodgman in homogeneous clip space against the near and far planes, w >= min_w and
// the guard band. An edge's intersection is always computed from its inside end, so the two
// triangles sharing an edge get the same new vertex (no cracks along clip planes).
void clip(ContextImpl& c, const Link& l, const WindowTransform& wt, Chunk& ch, const Scissor& sc, Culling cull,
          const uint32_t v[3]) {
    const VertexStore& vs = c.verts;
    const size_t na = l.interp.size();
    constexpr int max_verts = 3 + 7;
    for (int i = 0; i < 2; ++i) {
        ch.poly_pos[i].resize(4 * max_verts);
        ch.poly_attr[i].resize(std::max<size_t>(1, na) * max_verts);
    }
    int n = 3, cur = 0;
    for (int k = 0; k < 3; ++k) {
        for (int q = 0; q < 4; ++q) ch.poly_pos[0][4 * k + q] = vs.position(q)[v[k]];
        for (size_t j = 0; j < na; ++j) ch.poly_attr[0][k * na + j] = vs.attrs[v[k] * na + j];
    }
    auto distance = [&](int plane, const double* p) {
        const double x = p[0], y = p[1], z = p[2], w = p[3];
        switch (plane) {
        case 0: return z + w;
        case 1: return w - z;
        case 2: return w - double(min_w);
        case 3: return x + double(wt.gx) * w;
        case 4: return double(wt.gx) * w - x;
        case 5: return y + double(wt.gy) * w;
        default: return double(wt.gy) * w - y;
        }
    };
    for (int plane = 0; plane < 7 && n >= 3; ++plane) {
        double d[max_verts];
        bool any_out = false;
        for (int k = 0; k < n; ++k) any_out |= (d[k] = distance(plane, &ch.poly_pos[cur][4 * k])) < 0;
        if (!any_out) continue;
        const double* pin = ch.poly_pos[cur].data();
        const float* ain = ch.poly_attr[cur].data();
        double* pout = ch.poly_pos[1 - cur].data();
        float* aout = ch.poly_attr[1 - cur].data();
        int m = 0;
        for (int k = 0; k < n && m < max_verts; ++k) {
            const int k2 = (k + 1) % n;
            if (d[k] >= 0) {
                std::copy(pin + 4 * k, pin + 4 * k + 4, pout + 4 * m);
                std::copy(ain + k * na, ain + k * na + na, aout + m * na);
                ++m;
            }
            if ((d[k] >= 0) != (d[k2] >= 0) && m < max_verts) {
                const int i = d[k] >= 0 ? k : k2, o = d[k] >= 0 ? k2 : k;
                const double t = d[i] / (d[i] - d[o]);
                for (int q = 0; q < 4; ++q) pout[4 * m + q] = pin[4 * i + q] + t * (pin[4 * o + q] - pin[4 * i + q]);
                for (size_t j = 0; j < na; ++j)
                    aout[m * na + j] =
                        float(double(ain[i * na + j]) + t * (double(ain[o * na + j]) - double(ain[i * na + j])));
                ++m;
            }
        }
        n = m;
        cur = 1 - cur;
    }
    Stats& st = ch.stats;
    ++st.triangles_clipped;
    if (n < 3) {
        ++st.triangles_offscreen;
        return;
    }
    const uint32_t first = uint32_t(ch.clip.win.size());
    for (int k = 0; k < n; ++k) {
        const double* p = &ch.poly_pos[cur][4 * k];
        ch.clip.win.push_back(to_window(wt, float(p[0]), float(p[1]), float(p[2]), std::max(float(p[3]), min_w)));
        ch.clip.attrs.insert(ch.clip.attrs.end(), &ch.poly_attr[cur][k * na], &ch.poly_attr[cur][k * na] + na);
    }
    st.triangles_from_clipping += n - 2;
    BinCounts counts;
    for (int k = 1; k + 1 < n; ++k) {
        const Window &a = ch.clip.win[first], &b = ch.clip.win[first + k], &d = ch.clip.win[first + k + 1];
        const Floor f = sc.floors ? depth_floor(a, b, d, sc.zmin, sc.zmax, sc.floors) : Floor{no_floor, true};
        bin(c, ch, sc, cull, counts, bin_listed, clip_ref | first, clip_ref | (first + k), clip_ref | (first + k + 1),
            a, b, d, f.floor, f.ccw);
    }
    counts.add_to(st);
}

// Binning's common case, 8 triangles of an indexed list at a time (numbers number0 + i, vertices
// v[k][i]; lanes from `count` on repeat the last): the outcodes, areas, culling, boxes, tiles,
// depth floors and single tiles' regions in vectors, then the entries appended in submission
// order. A triangle with a vertex to clip or not finite, or a side of 128 pixels or more in x or
// y (its area would not fit a 32-bit lane), takes `one` (the scalar path: number, vertices, floor,
// winding) with its floor.
template <class One>
SMASH_INLINE void bin8(const ContextImpl& c, Chunk& ch, const Scissor& sc, Culling cull, BinCounts& n,
                       uint64_t& nonfinite, uint64_t& offscreen, uint32_t number0, int count, const uint32_t (&v)[3][8],
                       One&& one) {
    const VertexStore& vs = c.verts;
    int32_t co[8], ca[8];
    for (int i = 0; i < 8; ++i) {
        const uint8_t c0 = vs.code[v[0][i]], c1 = vs.code[v[1][i]], c2 = vs.code[v[2][i]];
        co[i] = c0 | c1 | c2, ca[i] = c0 & c1 & c2;
    }
    // The vertices' Windows, transposed: 8 words from each (one Window of slack past the last).
    i32x8 fx[3], fy[3];
    f32x8 x[3], y[3], z[3];
    for (int k = 0; k < 3; ++k) {
        f32x8 r[8], w[8];
        for (int i = 0; i < 8; ++i) r[i] = load8(reinterpret_cast<const float*>(&vs.win[v[k][i]]));
        transpose8<5>(r, w);
        fx[k] = reinterpret_cast<i32x8>(w[0]), fy[k] = reinterpret_cast<i32x8>(w[1]);
        x[k] = w[2], y[k] = w[3], z[k] = w[4];
    }
    constexpr i32x8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
    const i32x8 code_or = load8i(co), code_and = load8i(ca), live = lane < count;
    const i32x8 nonfin = live & ((code_or & int32_t(oc_nonfinite)) != 0);
    const i32x8 out = live & ~nonfin & ((code_and & int32_t(oc_outside)) != 0);
    // Differences in unsigned lanes: those of vertices to clip may be anything.
    const auto diff = [](i32x8 p, i32x8 q)
                          SMASH_INLINE_LAMBDA { return reinterpret_cast<u32x8>(p) - reinterpret_cast<u32x8>(q); };
    const auto magnitude = [](u32x8 d) SMASH_INLINE_LAMBDA { return reinterpret_cast<i32x8>(d) < 0 ? 0u - d : d; };
    const u32x8 ax = diff(fx[1], fx[0]), ay = diff(fy[1], fy[0]), bx = diff(fx[2], fx[0]), by = diff(fy[2], fy[0]);
    const u32x8 side = magnitude(ax) | magnitude(ay) | magnitude(bx) | magnitude(by);
    const i32x8 scalar = live & ~nonfin & ~out & (((code_or & int32_t(oc_clip)) != 0) | (side >= (1u << 15)));
    const i32x8 vec = live & ~nonfin & ~out & ~scalar;
    for (int k = 0; k < 3; ++k) fx[k] &= vec, fy[k] &= vec;         // the other lanes' boxes are not used
    const i32x8 area = reinterpret_cast<i32x8>(ax * by - bx * ay);  // exact in vec's lanes
    const i32x8 ccw = area > 0, zero = vec & (area == 0);
    const i32x8 culled = vec & ~zero & ((ccw & -int32_t(cull.ccw)) | (~ccw & -int32_t(cull.cw)));
    // Pixels whose centre, or with multisampling a sample, can lie inside the box (bin's rule).
    const int32_t half = subpixel / 2 + sc.reach, back = subpixel / 2 - sc.reach;
    i32x8 px0 = (vmin(fx[0], vmin(fx[1], fx[2])) - half + subpixel - 1) >> subpixel_bits;
    i32x8 px1 = (vmax(fx[0], vmax(fx[1], fx[2])) - back) >> subpixel_bits;
    i32x8 py0 = (vmin(fy[0], vmin(fy[1], fy[2])) - half + subpixel - 1) >> subpixel_bits;
    i32x8 py1 = (vmax(fy[0], vmax(fy[1], fy[2])) - back) >> subpixel_bits;
    const i32x8 kept = vec & ~zero & ~culled;
    const i32x8 none = kept & ((px0 > px1) | (py0 > py1));
    px0 = vmax(px0, i32x8{} + sc.x0), px1 = vmin(px1, i32x8{} + sc.x1);
    py0 = vmax(py0, i32x8{} + sc.y0), py1 = vmin(py1, i32x8{} + sc.y1);
    const i32x8 off = kept & ~none & ((px0 > px1) | (py0 > py1));
    const i32x8 binned = kept & ~none & ~off;
    const Floors8 f = sc.floors ? depth_floors(x, y, z, sc.zmin, sc.zmax, sc.floors)
                                : Floors8{i32x8{} + int32_t(no_floor), i32x8{} - 1};
    // Scissor::tile in 32-bit lanes (p in [0, 65536) where binned): tile_inv = hi 2^16 + lo, and
    // floor(p tile_inv / 2^32) = floor((p hi + floor(p lo / 2^16)) / 2^16), each product < 2^32.
    const uint32_t inv_hi = uint32_t(sc.tile_inv >> 16), inv_lo = uint32_t(sc.tile_inv & 0xffff);
    const auto tile = [&](i32x8 p) SMASH_INLINE_LAMBDA {
        const u32x8 q = reinterpret_cast<u32x8>(p);
        return reinterpret_cast<i32x8>((q * inv_hi + ((q * inv_lo) >> 16)) >> 16);
    };
    const i32x8 tx0 = tile(px0), tx1 = tile(px1), ty0 = tile(py0), ty1 = tile(py1);
    const i32x8 single = (tx0 == tx1) & (ty0 == ty1);
    // A single tile's regions (RegionGrid::of), where the triangle has a floor.
    const i32x8 ox = tx0 * sc.T, oy = ty0 * sc.T, last = i32x8{} + (sc.T - 1);
    const int bits = sc.regions.bits;
    const i32x8 regions = (vmax(px0, ox) - ox) >> bits | ((vmin(px1, ox + last) - ox) >> bits) << 3 |
                          ((vmax(py0, oy) - oy) >> bits) << 6 | ((vmin(py1, oy + last) - oy) >> bits) << 9;
    const i32x8 floor = (f.ccw == ccw) ? f.floor : i32x8{} + int32_t(no_floor);
    const i32x8 entry = (int32_t(number0) + lane) | (ccw ? i32x8{} : i32x8{} + int32_t(bin_swapped));
    int32_t e[8], fl[8], tl[8], b[4][8];
    store8i(e, entry);
    store8i(fl, single & (floor != 0) ? floor | regions : floor);
    store8i(tl, ty0 * c.fb.tiles_x() + tx0);
    store8i(b[0], px0), store8i(b[1], px1), store8i(b[2], py0), store8i(b[3], py1);
    const uint32_t m_scalar = negative_lanes(scalar), m_single = negative_lanes(single);
    uint64_t entries = 0;
    for (uint32_t m = negative_lanes(binned) | m_scalar; m; m &= m - 1) {
        const int i = std::countr_zero(m);
        if (m_scalar >> i & 1) {
            const uint32_t t[3] = {v[0][i], v[1][i], v[2][i]};
            one(number0 + uint32_t(i), t, uint32_t(f.floor[i]), f.ccw[i] != 0);
        } else if (m_single >> i & 1) {
            add_entry(ch, uint32_t(tl[i]), {uint32_t(e[i]), uint32_t(fl[i])});
            ++entries;
        } else {
            entries += append(c, ch, sc, uint32_t(e[i]), uint32_t(fl[i]), b[0][i], b[1][i], b[2][i], b[3][i]);
        }
    }
    const auto lanes = [](i32x8 m) SMASH_INLINE_LAMBDA { return uint64_t(std::popcount(negative_lanes(m))); };
    nonfinite += lanes(nonfin);
    offscreen += lanes(out);
    n.zero_area += lanes(zero), n.culled += lanes(culled), n.no_samples += lanes(none), n.offscreen += lanes(off);
    n.binned += lanes(binned), n.entries += entries;
}

}  // namespace

void setup_triangles(ContextImpl& c, const Link& l, const WindowTransform& wt, Chunk& ch, Primitive mode,
                     size_t first_tri, size_t ntris, size_t base, const uint32_t* indices) {
    const VertexStore& vs = c.verts;
    const Scissor sc = scissor(c);
    const Culling cull = culling(c);
    BinCounts counts;
    uint64_t nonfinite = 0, offscreen = 0;
    // floor: the triangle's depth floor where its winding is ccw (depth_floors).
    const auto triangle = [&](uint32_t number, const uint32_t v[3], uint32_t floor, bool ccw) SMASH_INLINE_LAMBDA {
        const uint8_t c0 = vs.code[v[0]], c1 = vs.code[v[1]], c2 = vs.code[v[2]];
        if ((c0 | c1 | c2) & oc_nonfinite) {
            ++nonfinite;
        } else if (c0 & c1 & c2 & oc_outside) {
            ++offscreen;
        } else if ((c0 | c1 | c2) & oc_clip) {
            clip(c, l, wt, ch, sc, cull, v);
        } else {
            bin(c, ch, sc, cull, counts, number, v[0], v[1], v[2], vs.win[v[0]], vs.win[v[1]], vs.win[v[2]], floor,
                ccw);
        }
    };
    if (mode == Primitive::Triangles && indices) {  // the common case, 8 at a time in vectors
        for (size_t t0 = first_tri; t0 < first_tri + ntris; t0 += 8) {
            const int n = int(std::min<size_t>(8, first_tri + ntris - t0));
            uint32_t v[3][8];
            for (int i = 0; i < 8; ++i)
                for (int k = 0; k < 3; ++k)
                    v[k][i] = uint32_t(indices[3 * (t0 + size_t(std::min(i, n - 1))) + size_t(k)] - base);
            // t < 2^30: a draw's count is an int
            bin8(c, ch, sc, cull, counts, nonfinite, offscreen, uint32_t(t0), n, v, triangle);
        }
    } else {
        const auto vertex = [&](size_t k) -> uint32_t { return indices ? uint32_t(indices[k] - base) : uint32_t(k); };
        for (size_t t = first_tri; t < first_tri + ntris; ++t) {
            uint32_t v[3] = {0, 0, 0};
            switch (mode) {
            case Primitive::Triangles: v[0] = vertex(3 * t), v[1] = vertex(3 * t + 1), v[2] = vertex(3 * t + 2); break;
            case Primitive::TriangleStrip:  // odd triangles swap their first two vertices: one winding
                v[0] = vertex(t % 2 ? t + 1 : t), v[1] = vertex(t % 2 ? t : t + 1), v[2] = vertex(t + 2);
                break;
            case Primitive::TriangleFan: v[0] = vertex(0), v[1] = vertex(t + 1), v[2] = vertex(t + 2); break;
            }
            const Floor f = sc.floors
                                ? depth_floor(vs.win[v[0]], vs.win[v[1]], vs.win[v[2]], sc.zmin, sc.zmax, sc.floors)
                                : Floor{no_floor, true};
            triangle(bin_listed, v, f.floor, f.ccw);
        }
    }
    Stats& st = ch.stats;
    st.triangles_in += ntris;
    st.triangles_nonfinite += nonfinite;
    st.triangles_offscreen += offscreen;
    counts.add_to(st);
    if (!ch.clip.win.empty()) {  // slack past the last vertex for the rasterizer's wide loads
        ch.clip.attrs.resize(ch.clip.attrs.size() + attr_slack);
        ch.clip.win.push_back(Window{});
    }
}

}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
