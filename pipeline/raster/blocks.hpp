// A triangle by 4x4 blocks: whole-block accept and reject, coverage of each lane from the edge
// values, the early depth test, and the covered lanes staged (packed by Packing). Multisampled
// triangles go to samples.hpp, narrow ones to stamps.hpp.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

#include "context_impl.hpp"
#include "depth_test.hpp"
#include "hidden.hpp"
#include "lanes.hpp"
#include "samples.hpp"
#include "simd.hpp"
#include "stamps.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

void TileJob::triangle(const SetupGroup& g, int t) {
    const int px0 = g.px0[t], px1 = g.px1[t], py0 = g.py0[t], py1 = g.py1[t];
    if (px0 > px1 || py0 > py1) return;
    Stats& st = s.stats;
    if (hide && hidden(px0, px1, py0, py1, g.zlo[t])) {
        ++st.triangles_hidden;
        return;
    }
    if (pattern.count > 1) return triangle_samples(g, t);
    if (by_rows && g.stamp[t]) return g.stamp[t] == 8 ? stamps<8>(g, t) : stamps<4>(g, t);
    const int T = c.fb.tile_size();
    const int32_t half = subpixel / 2;
    int64_t X[3], Y[3], A[3], B[3], bias[3], lo[3], hi[3];
    const bool narrow = g.narrow[t];
    for (int i = 0; i < 3; ++i) {
        X[i] = g.X[i][t], Y[i] = g.Y[i][t], A[i] = g.A[i][t], B[i] = g.B[i][t], bias[i] = g.bias[i][t];
        const int64_t a = A[i] * subpixel, b = B[i] * subpixel;
        // The smallest and largest offset over the block: whole-block accept and reject.
        lo[i] = std::min<int64_t>(0, 3 * a) + std::min<int64_t>(0, 3 * b) - bias[i];
        hi[i] = std::max<int64_t>(0, 3 * a) + std::max<int64_t>(0, 3 * b) - bias[i];
    }
    // Each lane's offset from the block's first lane, per edge, in int32 (all but huge triangles,
    // whose blocks take the offsets in int64 as they go: lanes 0-7, 8-15). In wrapping unsigned
    // arithmetic (the same instructions and bits): a huge triangle's offsets overflow int32, which
    // is undefined for signed vectors, and it never reads them.
    const auto wrap = [](int64_t v) { return uint32_t(int32_t(v)); };
    i32x8 off32[3][2];
    for (int i = 0; i < 3; ++i)
        for (int h = 0; h < 2; ++h)
            off32[i][h] = i32x8(wrap(A[i] * subpixel) * u32x8(lane_xi[h]) + wrap(B[i] * subpixel) * u32x8(lane_yi[h]));
    const SetupGroup::Column<double> pa{g.pa, t}, pb{g.pb, t}, pc{g.pc, t};
    const SetupGroup::Column<float> dlx{g.dlx, t}, dly{g.dly, t};
    const float z0 = g.z[0][t], z1 = g.z[1][t], z2 = g.z[2][t];
    const float zmin = std::min(c.depth_near, c.depth_far), zmax = std::max(c.depth_near, c.depth_far);

    Framebuffer& fb = c.fb;
    const bool less = c.func == DepthFunc::Less, write = c.depth_write;
    bool staged = false;  // this triangle has a segment among the staged lanes
    // Fragments of the 4x4 block at (bx, by) whose lanes `cov` are covered (the block inside the
    // tile): barycentrics, depth, the early depth test, then the lanes taken
    // staged with their segment.
    const auto emit = [&](int bx, int by, uint32_t cov) SMASH_INLINE_LAMBDA {
        st.fragments_covered += std::popcount(cov);
        alignas(64) float lam0[block_lanes], lam1[block_lanes], lam2[block_lanes], z[block_lanes];
        const double cx = bx + 0.5, cy = by + 0.5;  // the block's first pixel centre
        const float l0 = float(pa[0] * cx + pb[0] * cy + pc[0]), l1 = float(pa[1] * cx + pb[1] * cy + pc[1]),
                    l2 = float(pa[2] * cx + pb[2] * cy + pc[2]);
        for (int h = 0; h < 2; ++h) {
            const f32x8 m0 = l0 + dlx[0] * lane_xf[h] + dly[0] * lane_yf[h];
            const f32x8 m1 = l1 + dlx[1] * lane_xf[h] + dly[1] * lane_yf[h];
            const f32x8 m2 = l2 + dlx[2] * lane_xf[h] + dly[2] * lane_yf[h];
            // v0 + l1 (v1 - v0) + l2 (v2 - v0): the weights sum to 1 only up to rounding, so this
            // form keeps a constant exact (and a plane's depth where two vertices agree).
            // Clamped as std::min(std::max(.., zmin), zmax), NaN staying NaN.
            f32x8 zh = z0 + m1 * (z1 - z0) + m2 * (z2 - z0);
            zh = zh < zmin ? splat8(zmin) : zh;
            zh = zmax < zh ? splat8(zmax) : zh;
            store8(lam0 + 8 * h, m0), store8(lam1 + 8 * h, m1), store8(lam2 + 8 * h, m2), store8(z + 8 * h, zh);
        }
        if (early && test) {
            uint32_t pass = 0;
            float* const zrow = depth(bx, by);
            const size_t stride = target.depth_stride;
            // The whole block in vectors where it lies inside the buffer (blocks never straddle
            // tiles, so the lanes it rewrites unchanged are this thread's).
            if ((less || c.func == DepthFunc::LEqual) && bx + 3 < fb.width() && by + 3 < fb.height()) {
                f32x8 zv[2], zb[2];
                i32x8 passv[2];
                for (int h = 0; h < 2; ++h) {
                    zv[h] = load8(z + 8 * h), zb[h] = load_half_block(zrow + 2 * h * stride, stride);
                    passv[h] = (less ? zv[h] < zb[h] : zv[h] <= zb[h]) & lanes_of(cov >> (8 * h));
                }
                pass = negative_lanes(passv[0], passv[1]);
                if (back_pass)
                    if (const uint32_t ties =
                            negative_lanes((zv[0] == zb[0]) & lanes_of(cov), (zv[1] == zb[1]) & lanes_of(cov >> 8))) {
                        pass = break_ties(
                            pass, ties, bx, by, [](int k) { return lx[size_t(k)]; },
                            [](int k) { return ly[size_t(k)]; }, g.order[t]);
                        for (int h = 0; h < 2; ++h) passv[h] = lanes_of(pass >> (8 * h));
                    }
                for (int h = 0; write && h < 2; ++h)
                    if (pass >> (8 * h) & 0xffu)
                        store_half_block(zrow + 2 * h * stride, stride, passv[h] ? zv[h] : zb[h]);
            } else
                for (uint32_t m = cov; m; m &= m - 1) {
                    const int k = std::countr_zero(m);
                    float* zb = zrow + size_t(ly[k]) * stride + lx[k];
                    bool passes = less ? z[k] < *zb : depth_pass(c.func, z[k], *zb);
                    if (back_pass && z[k] == *zb && came_first(bx + lx[k], by + ly[k], g.order[t])) passes = less;
                    if (passes) {
                        pass |= 1u << k;
                        if (write) *zb = z[k];
                    }
                }
            st.fragments_early_z_rejected += std::popcount(cov & ~pass);
            cov = pass;
            if (!cov) return;
        }
        ++st.blocks_shaded;

        // Which of the block's lanes go to the batch, and where.
        uint32_t take = 0xffffu;  // Blocks: all 16, uncovered ones masked
        if (packing == Packing::Lanes) {
            take = cov;
        } else if (packing == Packing::Quads) {  // whole quads: their helper lanes feed derivatives
            take = 0;
            for (int qd = 0; qd < 4; ++qd)
                if (cov & (0xfu << (4 * qd))) take |= 0xfu << (4 * qd);
        }
        make_room(g, t, std::popcount(take), staged);
        // The lanes taken, packed by permuting each half block (8 lanes stored, the stage
        // arrays' slack taking those past the last).
        const uint32_t block_pos = uint32_t(bx) | uint32_t(by) << 16;
        int n = s.nlanes;
        for (int h = 0; h < 2; ++h) {
            const uint32_t t8 = take >> (8 * h) & 0xffu;
            if (!t8) continue;
            stage8(n, t8, load8(lam0 + 8 * h), load8(lam1 + 8 * h), load8(lam2 + 8 * h), load8(z + 8 * h),
                   block_pos + lane_pos8[h]);
            n += std::popcount(t8);
        }
        // Coverage: every lane taken is covered, or (blocks, quads) the covered ones among them.
        if (take == cov) {
            set_few_bits(s.mask.data(), unsigned(s.nlanes), unsigned(n - s.nlanes));
            // The lane this one covers again is dropped (taken lanes are covered here), half a
            // block at a time (its pixels are distinct).
            if (overdraw) {
                int32_t* const own = s.owner.data() + (by - ty0) * T + (bx - tx0);
                int k = s.nlanes;
                for (int h = 0; h < 2; ++h) {
                    const uint32_t t8 = take >> (8 * h) & 0xffu;
                    int32_t* const rows = own + 2 * h * T;
                    store_half_block(rows, size_t(T), replace_owners(load_half_block(rows, size_t(T)), t8, k));
                    k += std::popcount(t8);
                }
            }
        } else {
            int k = s.nlanes;
            for (uint32_t m = take; m; m &= m - 1, ++k)
                if (cov >> std::countr_zero(m) & 1) s.mask[k / 32] |= 1u << (k % 32);
        }
        s.nlanes = n;
    };
    // The lanes of a block outside the triangle, from the edge values at its first lane.
    const auto outside_lanes = [&](const int64_t* e) SMASH_INLINE_LAMBDA {
        const int64_t e0 = e[0] - bias[0], e1 = e[1] - bias[1], e2 = e[2] - bias[2];
        uint32_t out = 0;
        if (narrow) {
            const auto clamp = [](int64_t v) { return int32_t(std::clamp(v, -narrow_edge, narrow_edge)); };
            const int32_t n0 = clamp(e0), n1 = clamp(e1), n2 = clamp(e2);
            out = negative_lanes((n0 + off32[0][0]) | (n1 + off32[1][0]) | (n2 + off32[2][0]),
                                 (n0 + off32[0][1]) | (n1 + off32[1][1]) | (n2 + off32[2][1]));
        } else {
            const int64_t ee[3] = {e0, e1, e2};
            for (int h = 0; h < 2; ++h) {
                i64x8 any{};
                for (int i = 0; i < 3; ++i)
                    for (int q = 0; q < 8; ++q)
                        any[q] |=
                            ee[i] + A[i] * subpixel * lx[size_t(8 * h + q)] + B[i] * subpixel * ly[size_t(8 * h + q)];
                out |= negative_lanes(any) << (8 * h);
            }
        }
        return out;
    };
    const auto edges_at = [&](int x, int y, int64_t* e) SMASH_INLINE_LAMBDA {
        const int64_t sx = int64_t(x) * subpixel + half, sy = int64_t(y) * subpixel + half;
        for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3;
            e[i] = A[i] * (sx - X[j]) + B[i] * (sy - Y[j]);
        }
    };
    const int bx0 = g.bx0[t], by0 = g.by0[t];
    int64_t step[3];
    for (int i = 0; i < 3; ++i) step[i] = A[i] * 4 * subpixel;
    for (int by = by0; by <= py1; by += 4) {
        const uint32_t rows = span(rows_from, rows_upto, py0 - by, py1 - by);
        int64_t e[3];
        edges_at(bx0 - 4, by, e);
        for (int bx = bx0; bx <= px1; bx += 4) {
            ++st.blocks_tested;
            bool outside = false, inside = true;
            for (int i = 0; i < 3; ++i) {
                e[i] += step[i];
                outside |= e[i] + hi[i] < 0;
                inside &= e[i] + lo[i] >= 0;
            }
            if (outside) continue;
            uint32_t cov = rows & span(columns_from, columns_upto, px0 - bx, px1 - bx);
            if (!inside) cov &= ~outside_lanes(e);
            if (cov) emit(bx, by, cov);
        }
    }
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
