// Triangle set-up, 8 triangles at a time in vectors: boxes, first blocks, the exact integer edge
// functions with the top-left rule, barycentric planes and perspective weights.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "context_impl.hpp"
#include "hidden.hpp"
#include "simd.hpp"
#include "stamps.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// The set-up of up to 8 triangles of a bin, computed together (lane t: the bin's triangle t of the
// group; lanes past the group's end repeat its last triangle).
void TileJob::setup(const Chunk& ch, const uint32_t* ids, int n, SetupGroup& g) {
    const VertexStore& vs = c.verts;
    const size_t na = l.interp.size();
    const int T = c.fb.tile_size();
    // Vertex k of the 8 triangles: their Windows' words as 8 rows (32 bytes from each, the stores
    // keep one Window of slack), transposed into a vector per word.
    alignas(32) float wx[3][8], wy[3][8], oow[3][8];
    Tri tri[8];
    for (int t = 0; t < 8; ++t) tri[t] = c.triangle(ch, ids[std::min(t, n - 1)]);
    for (int k = 0; k < 3; ++k) {
        f32x8 r[8];
        for (int t = 0; t < 8; ++t) {
            const uint32_t ref = tri[t].v[k];
            const bool clipped = ref & clip_ref;
            const uint32_t i = ref & ~clip_ref;
            r[t] = load8(reinterpret_cast<const float*>((clipped ? ch.clip.win.data() : vs.win.data()) + i));
            g.attr[k][t] = (clipped ? ch.clip.attrs.data() : vs.attrs.data()) + i * na;
        }
        f32x8 w[6];
        transpose8<6>(r, w);
        store8(reinterpret_cast<float*>(g.X[k]), w[0]), store8(reinterpret_cast<float*>(g.Y[k]), w[1]);
        store8(wx[k], w[2]), store8(wy[k], w[3]), store8(g.z[k], w[4]), store8(oow[k], w[5]);
    }
    i32x8 X[3], Y[3];
    for (int k = 0; k < 3; ++k) X[k] = load8i(g.X[k]), Y[k] = load8i(g.Y[k]);
    // The pixels whose centres the triangle's box holds (u), and those inside the tile and the
    // viewport (p).
    // Multisampled: the pixels one of whose samples the box can hold (binning's box).
    const int32_t half = subpixel / 2 + pattern.reach, back = subpixel / 2 - pattern.reach;
    const i32x8 ux0 = (vmin(X[0], vmin(X[1], X[2])) + (subpixel - 1 - half)) >> subpixel_bits;
    const i32x8 ux1 = (vmax(X[0], vmax(X[1], X[2])) - back) >> subpixel_bits;
    const i32x8 uy0 = (vmin(Y[0], vmin(Y[1], Y[2])) + (subpixel - 1 - half)) >> subpixel_bits;
    const i32x8 uy1 = (vmax(Y[0], vmax(Y[1], Y[2])) - back) >> subpixel_bits;
    const i32x8 px0 = vmax(ux0, i32x8{} + x0), px1 = vmin(ux1, i32x8{} + x1);
    const i32x8 py0 = vmax(uy0, i32x8{} + y0), py1 = vmin(uy1, i32x8{} + y1);
    store8i(g.px0, px0), store8i(g.px1, px1), store8i(g.py0, py0), store8i(g.py1, py1);
    // The blocks over the box from its corner in the tile (the fewest), from even coordinates
    // where the shader needs whole 2x2 quads, or from multiples of 4 where blocks from there would
    // leave the tile (tiles start at multiples of 4). From the box clipped to the tile alone, not
    // to the framebuffer or the viewport: a pixel's block, and so its interpolated bits, depend on
    // the triangle and the tile grid only. The first block reaching p0.
    const auto first_block = [&](i32x8 u0, i32x8 u1, int t0, i32x8 p0) SMASH_INLINE_LAMBDA {
        const i32x8 q0 = vmax(u0, i32x8{} + t0), q1 = vmin(u1, i32x8{} + (t0 + T - 1));
        i32x8 a = packing == Packing::Quads ? q0 & ~1 : q0;
        a = a + ((q1 - a) & ~3) + 3 > t0 + T - 1 ? q0 & ~3 : a;
        return a + ((p0 - a) & ~3);
    };
    store8i(g.bx0, first_block(ux0, ux1, tx0, px0)), store8i(g.by0, first_block(uy0, uy1, ty0, py0));
    // Edge i runs from vertex i+1 to vertex i+2: E_i(p) = A_i (p.x - x_j) + B_i (p.y - y_j), positive
    // inside (counter-clockwise, y up). Top-left rule: a pixel centre exactly on an edge belongs to
    // the triangle only for a left edge (going down) or a top edge (horizontal, going left), so an
    // edge shared by two triangles gives its pixels to exactly one of them. The bias turns
    // "E > 0, or E = 0 on a top-left edge" into "E - bias >= 0". Window coordinates stay within
    // the guard band (2^27 in fixed point): differences fit in int32.
    i32x8 A[3], B[3], narrow = i32x8{} - 1;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        A[i] = Y[j] - Y[k], B[i] = X[k] - X[j];
        store8i(g.A[i], A[i]), store8i(g.B[i], B[i]);
        // bias 0 where the edge goes down (dy = -A < 0) or left along a row
        store8i(g.bias[i], 1 + ((A[i] > 0) | ((A[i] == 0) & (B[i] < 0))));
        // Every block offset fits in int32 (narrow_edge): 3 subpixel (|A| + |B|) < 2^30.
        narrow &= vabs(A[i]) + vabs(B[i]) < int32_t(narrow_edge / (3 * subpixel));
    }
    store8i(g.narrow, narrow);
    if (by_rows) stamp_setup(g, X, Y, A, B);
    // Barycentrics lambda_i = a_i x + b_i y + c_i (in pixels) for interpolation, never for coverage:
    // from the vertices before snapping, so attributes follow the projected triangle rather
    // than one moved by up to 1/512 pixel (at silhouettes, where triangles are slivers, that
    // moves the interpolated values far). A triangle that snapping turned over or flattened
    // keeps the planes of its snapped vertices (binning made every snapped area positive).
    // In doubles, four triangles at a time.
    for (int h = 0; h < 2; ++h) {
        f64x4 x[3], y[3];
        for (int k = 0; k < 3; ++k) x[k] = to_f64(wx[k] + 4 * h), y[k] = to_f64(wy[k] + 4 * h);
        const auto area_of = [&] { return (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]); };
        f64x4 area = area_of();
        const i64x4 kept = area > 0;
        if (!(kept[0] & kept[1] & kept[2] & kept[3])) {  // the snapped vertices, in pixels, there
            for (int k = 0; k < 3; ++k) {
                x[k] = kept ? x[k] : to_f64(g.X[k] + 4 * h) * (1.0 / subpixel);
                y[k] = kept ? y[k] : to_f64(g.Y[k] + 4 * h) * (1.0 / subpixel);
            }
            area = area_of();
        }
        const f64x4 inv = 1.0 / area;
        for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3, k = (i + 2) % 3;
            const f64x4 pa = (y[j] - y[k]) * inv, pb = (x[k] - x[j]) * inv, pc = -(pa * x[j] + pb * y[j]);
            std::memcpy(g.pa[i] + 4 * h, &pa, sizeof pa);
            std::memcpy(g.pb[i] + 4 * h, &pb, sizeof pb);
            std::memcpy(g.pc[i] + 4 * h, &pc, sizeof pc);
            const f32x4 fa = __builtin_convertvector(pa, f32x4), fb = __builtin_convertvector(pb, f32x4);
            std::memcpy(g.dlx[i] + 4 * h, &fa, sizeof fa);
            std::memcpy(g.dly[i] + 4 * h, &fb, sizeof fb);
        }
        if (hide) depth_bound(g, h);
    }
    // Perspective: 1/w scaled so the largest is 1 (interpolation is invariant under a common
    // factor), and kept above 1e-30 so that the denominator is positive inside the triangle.
    // The perspective weights g_k = f_k / sum f with f_k = lambda_k q_k, affine in x and y.
    const f32x8 o0 = load8(oow[0]), o1 = load8(oow[1]), o2 = load8(oow[2]);
    f32x8 wmax = o0 < o1 ? o1 : o0;
    wmax = wmax < o2 ? o2 : wmax;
    for (int k = 0; k < 3; ++k) {
        f32x8 q = load8(oow[k]) / wmax;
        q = q < 1e-30f ? splat8(1e-30f) : q;
        store8(g.q[k], q);
        store8(g.dfx[k], load8(g.dlx[k]) * q), store8(g.dfy[k], load8(g.dly[k]) * q);
    }
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
