// A triangle by 4x4 blocks with coverage per sample (MSAA): per-sample edge tests and early
// depth, one fragment per pixel at the centroid of its covered samples, the samples staged.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "context_impl.hpp"
#include "depth_test.hpp"
#include "lanes.hpp"
#include "simd.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// Multisampled (ContextOptions::samples 4 or 8): the block path with coverage per sample. Each
// 4x4 block's edge values at its first pixel centre, in the same fixed point, plus each sample's
// offset (the sample positions lie on the sub-pixel grid, so a sample's test is as exact as a
// centre's, with the same top-left rule: an edge two triangles share gives each sample to one).
// A block every sample of which is inside skips the per-sample tests. Then per pixel: the
// depth at each covered sample from the depth plane, tested (early) per sample; a fragment for
// each pixel with a sample left, shaded once at the centroid of the samples the triangle covers
// there: the pixel centre where it covers them all, else their mean (GLSL's centroid: the mean
// of points inside a convex triangle lies inside it, so attributes are never extrapolated past
// it). Not the centre wherever the centre is covered: the fragments sharing a pixel then weigh
// shading points whose mean is the pixel centre, exact for shading linear over the pixel, and
// the peer sphere's interior (pixels split by its own triangles' edges) came out at RMSE 2.4e-4
// against the 8x8-supersampled ideal instead of 4.7e-4 (1 sample: 3.3e-4). Its sample mask goes
// to the compositor.
void TileJob::triangle_samples(const SetupGroup& g, int t) {
    const int px0 = g.px0[t], px1 = g.px1[t], py0 = g.py0[t], py1 = g.py1[t];
    const int S = pattern.count;
    Stats& st = s.stats;
    const int32_t half = subpixel / 2;
    int64_t X[3], Y[3], A[3], B[3], bias[3], lo[3], hi[3], so[3][8];
    bool narrow = true;
    for (int i = 0; i < 3; ++i) {
        X[i] = g.X[i][t], Y[i] = g.Y[i][t], A[i] = g.A[i][t], B[i] = g.B[i][t], bias[i] = g.bias[i][t];
        const int64_t a = A[i] * subpixel, b = B[i] * subpixel;
        int64_t smin = INT64_MAX, smax = INT64_MIN;
        for (int k = 0; k < S; ++k) {
            so[i][k] = A[i] * pattern.dx[k] + B[i] * pattern.dy[k];
            smin = std::min(smin, so[i][k]), smax = std::max(smax, so[i][k]);
        }
        // The smallest and largest offset over the block's samples: whole-block accept and reject.
        lo[i] = std::min<int64_t>(0, 3 * a) + std::min<int64_t>(0, 3 * b) + smin - bias[i];
        hi[i] = std::max<int64_t>(0, 3 * a) + std::max<int64_t>(0, 3 * b) + smax - bias[i];
        // Lane plus sample offsets below 2^30 in int32: (3 + 1/2) subpixel (|A| + |B|) of them.
        narrow &= (std::abs(A[i]) + std::abs(B[i])) * 4 * subpixel < narrow_edge;
    }
    i32x8 off32[3][2] = {};
    int32_t so32[3][8] = {};
    if (narrow)
        for (int i = 0; i < 3; ++i) {
            for (int h = 0; h < 2; ++h)
                off32[i][h] = int32_t(A[i] * subpixel) * lane_xi[h] + int32_t(B[i] * subpixel) * lane_yi[h];
            for (int k = 0; k < S; ++k) so32[i][k] = int32_t(so[i][k]);
        }
    const SetupGroup::Column<double> pa{g.pa, t}, pb{g.pb, t}, pc{g.pc, t};
    const SetupGroup::Column<float> dlx{g.dlx, t}, dly{g.dly, t};
    const float z0 = g.z[0][t], z1 = g.z[1][t], z2 = g.z[2][t];
    const float zmin = std::min(c.depth_near, c.depth_far), zmax = std::max(c.depth_near, c.depth_far);
    const bool less = c.func == DepthFunc::Less, write = c.depth_write;
    float sox[8], soy[8];  // sample offsets in pixels (exact)
    for (int k = 0; k < S; ++k) sox[k] = float(pattern.dx[k]) / subpixel, soy[k] = float(pattern.dy[k]) / subpixel;
    // Sample k's depth over half h of the block at (bx, by): the block path's form (its
    // barycentrics at the block's first pixel, in double, plus the lanes' offsets in float), at
    // the sample's position instead of the centre.
    const auto sample_plane = [&](int bx, int by, int k, float& b1, float& b2) SMASH_INLINE_LAMBDA {
        const double cx = bx + 0.5 + double(sox[k]), cy = by + 0.5 + double(soy[k]);
        b1 = float(pa[1] * cx + pb[1] * cy + pc[1]), b2 = float(pa[2] * cx + pb[2] * cy + pc[2]);
    };
    const auto sample_z8 = [&](float b1, float b2, int h) SMASH_INLINE_LAMBDA {
        const f32x8 m1 = b1 + dlx[1] * lane_xf[h] + dly[1] * lane_yf[h];
        const f32x8 m2 = b2 + dlx[2] * lane_xf[h] + dly[2] * lane_yf[h];
        f32x8 z = z0 + m1 * (z1 - z0) + m2 * (z2 - z0);
        z = z < zmin ? splat8(zmin) : z;
        return zmax < z ? splat8(zmax) : z;
    };
    const int fw = c.fb.width(), fh = c.fb.height(), T = c.fb.tile_size();
    const size_t plane = target.sample_stride, row = plane * size_t(S);
    bool staged = false;  // this triangle has a segment among the staged lanes
    // The fragments of the block at (bx, by) whose lanes cover samples cs[k] (lanes `any`): the
    // early depth test per sample, then the lanes staged with their samples (half a block at a
    // time, as the block path).
    const int32_t all = (1 << S) - 1;
    const auto emit_samples = [&](int bx, int by, const uint32_t* cs, uint32_t any) SMASH_INLINE_LAMBDA {
        // Per half block: each lane's covered samples (bit k), then those left after early z.
        i32x8 covered[2] = {}, live[2];
        for (int k = 0; k < S; ++k)
            for (int h = 0; h < 2; ++h) covered[h] |= lanes_of(cs[k] >> (8 * h)) & (1 << k);
        live[0] = covered[0], live[1] = covered[1];
        if (early && test) {
            float* const zb0 = target.sample_depth + target.sample_at(bx - tx0, by - ty0, 0, S);
            const bool vec = (less || c.func == DepthFunc::LEqual) && bx + 3 < fw && by + 3 < fh;
            for (int k = 0; k < S; ++k) {
                if (!cs[k]) continue;
                float b1, b2;
                sample_plane(bx, by, k, b1, b2);
                float* const zk = zb0 + size_t(k) * plane;
                for (int h = 0; h < 2; ++h) {
                    const uint32_t c8 = cs[k] >> (8 * h) & 0xffu;
                    if (!c8) continue;
                    const f32x8 z = sample_z8(b1, b2, h);
                    float* const zr = zk + size_t(2 * h) * row;
                    i32x8 pass;
                    if (vec) {
                        const f32x8 zb = load_half_block(zr, row);
                        pass = (less ? z < zb : z <= zb) & lanes_of(c8);
                        if (back_pass)
                            if (const uint32_t ties = negative_lanes((z == zb) & lanes_of(c8)))
                                pass = lanes_of(break_ties(
                                    negative_lanes(pass), ties, bx, by, [h](int q) { return lane_xi[h][q]; },
                                    [h](int q) { return lane_yi[h][q]; }, g.order[t], k));
                        if (write && negative_lanes(pass)) store_half_block(zr, row, pass ? z : zb);
                    } else {
                        pass = i32x8{};
                        for (uint32_t m = c8; m; m &= m - 1) {
                            const int q = std::countr_zero(m);
                            float* const d = zr + size_t(lane_yi[h][q] - 2 * h) * row + size_t(lane_xi[h][q]);
                            bool passes = less ? z[q] < *d : depth_pass(c.func, z[q], *d);
                            if (back_pass && z[q] == *d &&
                                came_first(bx + lane_xi[h][q], by + lane_yi[h][q], g.order[t], k))
                                passes = less;
                            if (passes) {
                                pass[q] = -1;
                                if (write) *d = z[q];
                            }
                        }
                    }
                    live[h] = pass ? live[h] : live[h] & ~(1 << k);
                }
            }
        }
        const uint32_t shade = negative_lanes(live[0] != 0, live[1] != 0);
        st.fragments_early_z_rejected += std::popcount(any & ~shade);
        if (!shade) return;
        ++st.blocks_shaded;
        uint32_t take = 0xffffu;  // Blocks: all 16
        if (packing == Packing::Lanes) {
            take = shade;
        } else if (packing == Packing::Quads) {
            take = 0;
            for (int qd = 0; qd < 4; ++qd)
                if (shade & (0xfu << (4 * qd))) take |= 0xfu << (4 * qd);
        }
        make_room(g, t, std::popcount(take), staged);
        // The shading point: the centroid of the covered samples (their mean offset: sums of
        // sixteenths, exact), which is the pixel centre where all are covered (the patterns'
        // mean), so those lanes take the centre's values as they are.
        const uint32_t whole = negative_lanes(covered[0] == all, covered[1] == all);
        const double cx = bx + 0.5, cy = by + 0.5;
        float l[3];
        for (int i = 0; i < 3; ++i) l[i] = float(pa[i] * cx + pb[i] * cy + pc[i]);
        const uint32_t block_pos = uint32_t(bx) | uint32_t(by) << 16;
        int n = s.nlanes;
        for (int h = 0; h < 2; ++h) {
            const uint32_t t8 = take >> (8 * h) & 0xffu;
            if (!t8) continue;
            f32x8 m[3];
            for (int i = 0; i < 3; ++i) m[i] = l[i] + dlx[i] * lane_xf[h] + dly[i] * lane_yf[h];
            if (const uint32_t off = (shade & ~whole) >> (8 * h) & 0xffu) {
                f32x8 sx{}, sy{}, count{};
                for (int k = 0; k < S; ++k) {
                    const i32x8 in = (covered[h] & (1 << k)) != 0;
                    sx += in ? splat8(sox[k]) : f32x8{}, sy += in ? splat8(soy[k]) : f32x8{};
                    count += in ? splat8(1.0f) : f32x8{};
                }
                const i32x8 moved = lanes_of(off);
                const f32x8 ox = sx / (moved ? count : splat8(1.0f)), oy = sy / (moved ? count : splat8(1.0f));
                for (int i = 0; i < 3; ++i) m[i] = moved ? m[i] + dlx[i] * ox + dly[i] * oy : m[i];
            }
            f32x8 z = z0 + m[1] * (z1 - z0) + m[2] * (z2 - z0);
            z = z < zmin ? splat8(zmin) : z;
            z = zmax < z ? splat8(zmax) : z;
            stage8(n, t8, m[0], m[1], m[2], z, block_pos + lane_pos8[h]);
            const i32x8 idx = compress_indices(t8);
            const i32x8 packed = __builtin_shuffle(live[h], idx);
            std::memcpy(s.smask.data() + n, &packed, sizeof packed);
            // Each sample's owner: the last staged lane writing it (taken lanes shade here).
            if (overdraw) {
                const i32x8 lane = n + lane_rank(t8);
                int32_t* const own = s.owner.data() + size_t(by + 2 * h - ty0) * size_t(S * T) + size_t(bx - tx0);
                for (int k = 0; k < S; ++k) {
                    int32_t* const rows = own + size_t(k) * size_t(T);
                    const i32x8 mine = lanes_of(t8) & ((live[h] & (1 << k)) != 0);
                    if (negative_lanes(mine))
                        store_half_block(rows, size_t(S * T), mine ? lane : load_half_block(rows, size_t(S * T)));
                }
            }
            n += std::popcount(t8);
        }
        // Mask bits: the taken lanes that shade (helper lanes of quads and blocks have none).
        if (take == shade) {
            set_few_bits(s.mask.data(), unsigned(s.nlanes), unsigned(n - s.nlanes));
        } else {
            int k = s.nlanes;
            for (uint32_t mm = take; mm; mm &= mm - 1, ++k)
                if (shade >> std::countr_zero(mm) & 1) s.mask[size_t(k) / 32] |= 1u << (k % 32);
        }
        // Depth tested after shading: each staged lane's depth at its samples.
        if (!early) {
            int k = s.nlanes;
            for (uint32_t mm = take; mm; mm &= mm - 1, ++k) {
                const int q = std::countr_zero(mm);
                for (int ks = 0; ks < S; ++ks) {
                    float b1, b2;
                    sample_plane(bx, by, ks, b1, b2);
                    s.sz[size_t(k) * size_t(S) + size_t(ks)] = sample_z8(b1, b2, q / 8)[q % 8];
                }
            }
        }
        s.nlanes = n;
    };
    const int bx0 = g.bx0[t], by0 = g.by0[t];
    for (int by = by0; by <= py1; by += 4) {
        const uint32_t rows = span(rows_from, rows_upto, py0 - by, py1 - by);
        for (int bx = bx0; bx <= px1; bx += 4) {
            ++st.blocks_tested;
            int64_t e[3];
            bool outside = false, inside = true;
            {
                const int64_t sx = int64_t(bx) * subpixel + half, sy = int64_t(by) * subpixel + half;
                for (int i = 0; i < 3; ++i) {
                    const int j = (i + 1) % 3;
                    e[i] = A[i] * (sx - X[j]) + B[i] * (sy - Y[j]);
                    outside |= e[i] + hi[i] < 0;
                    inside &= e[i] + lo[i] >= 0;
                }
            }
            if (outside) continue;
            const uint32_t box = rows & span(columns_from, columns_upto, px0 - bx, px1 - bx);
            if (!box) continue;
            // Lanes covering each sample.
            uint32_t cs[8], any = box;
            if (inside) {
                ++st.blocks_all_samples;
                for (int k = 0; k < S; ++k) cs[k] = box;
            } else if (narrow) {
                const auto clamp = [](int64_t v) { return int32_t(std::clamp(v, -narrow_edge, narrow_edge)); };
                const int32_t n0 = clamp(e[0] - bias[0]), n1 = clamp(e[1] - bias[1]), n2 = clamp(e[2] - bias[2]);
                any = 0;
                for (int k = 0; k < S; ++k) {
                    const int32_t m0 = n0 + so32[0][k], m1 = n1 + so32[1][k], m2 = n2 + so32[2][k];
                    cs[k] = box & ~negative_lanes((m0 + off32[0][0]) | (m1 + off32[1][0]) | (m2 + off32[2][0]),
                                                  (m0 + off32[0][1]) | (m1 + off32[1][1]) | (m2 + off32[2][1]));
                    any |= cs[k];
                }
            } else {  // huge triangles: int64 lane by lane
                any = 0;
                for (int k = 0; k < S; ++k) cs[k] = 0;
                for (uint32_t m = box; m; m &= m - 1) {
                    const int q = std::countr_zero(m);
                    int64_t v[3];
                    for (int i = 0; i < 3; ++i)
                        v[i] = e[i] - bias[i] + A[i] * subpixel * lx[q] + B[i] * subpixel * ly[q];
                    for (int k = 0; k < S; ++k)
                        if (((v[0] + so[0][k]) | (v[1] + so[1][k]) | (v[2] + so[2][k])) >= 0)
                            cs[k] |= 1u << q, any |= 1u << q;
                }
            }
            if (!any) continue;
            st.fragments_covered += std::popcount(any);
            emit_samples(bx, by, cs, any);
        }
    }
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
