// Primitive assembly, homogeneous clipping, culling and binning into screen tiles.
#include <algorithm>

#include "context_impl.hpp"
#include "depth_floor.hpp"

#define SMASH_ALWAYS_INLINE __attribute__((always_inline))

namespace smash::pipeline::detail {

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

// Sets up one triangle in window coordinates and appends it to the bins of the tiles its
// bounding box touches. Drops zero-area, culled and sample-free triangles (counted). `number`:
// its number in the draw's index list, or bin_listed to keep its vertices r0..r2 in the chunk.
// `floor_for`: its depth floor (depth_floor.hpp), kept where its snapped winding is the one
// the floor holds for (`floor_ccw`).
SMASH_ALWAYS_INLINE inline void bin(ContextImpl& c, Chunk& ch, const Scissor& sc, Culling cull, BinCounts& n,
                                    uint32_t number, uint32_t r0, uint32_t r1, uint32_t r2, const Window& a,
                                    const Window& b, const Window& d, uint32_t floor_for, bool floor_ccw) {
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
    const int tx = c.fb.tiles_x();
    const int tx0 = sc.tile(px0), tx1 = sc.tile(px1), ty0 = sc.tile(py0), ty1 = sc.tile(py1);
    const auto add = [&](int t, int x, int y) SMASH_ALWAYS_INLINE {
        auto& bin = ch.bins[size_t(t)];
        if (bin.empty()) ch.used_tiles.push_back(uint32_t(t));
        bin.push_back({entry, floor ? floor | sc.regions.of(px0, px1, py0, py1, x * sc.T, y * sc.T, sc.T) : no_floor});
    };
    if (tx0 == tx1 && ty0 == ty1) {  // most triangles
        add(ty0 * tx + tx0, tx0, ty0);
    } else {
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int x = tx0; x <= tx1; ++x) add(ty * tx + x, x, ty);
    }
    n.entries += uint64_t((tx1 - tx0 + 1) * (ty1 - ty0 + 1));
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

}  // namespace

void setup_triangles(ContextImpl& c, const Link& l, const WindowTransform& wt, Chunk& ch, Primitive mode,
                     size_t first_tri, size_t ntris, size_t base, const uint32_t* indices) {
    const VertexStore& vs = c.verts;
    const Scissor sc = scissor(c);
    const Culling cull = culling(c);
    BinCounts counts;
    uint64_t nonfinite = 0, offscreen = 0;
    // floor: the triangle's depth floor where its winding is ccw (depth_floors).
    const auto triangle = [&](uint32_t number, const uint32_t v[3], uint32_t floor, bool ccw) SMASH_ALWAYS_INLINE {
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
    if (mode == Primitive::Triangles && indices) {  // the common case, without the general fetch
        // 4 at a time: their depth floors in vectors.
        for (size_t t0 = first_tri; t0 < first_tri + ntris; t0 += 4) {
            const int n = int(std::min<size_t>(4, first_tri + ntris - t0));
            uint32_t v[4][3];
            const Window* w[4][3];
            for (int i = 0; i < 4; ++i)
                for (int k = 0; k < 3; ++k) {
                    v[i][k] = uint32_t(indices[3 * (t0 + size_t(std::min(i, n - 1))) + size_t(k)] - base);
                    w[i][k] = &vs.win[v[i][k]];
                }
            const Floors f = sc.floors ? depth_floors(w, sc.zmin, sc.zmax, sc.floors) : Floors{};
            for (int i = 0; i < n; ++i)  // t < 2^30: a draw's count is an int
                triangle(uint32_t(t0) + uint32_t(i), v[i], f.floor[i], f.ccw[i] != 0);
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

}  // namespace smash::pipeline::detail
