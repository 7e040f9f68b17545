// Narrow triangles by stamps of 8 lanes (rows of 8 pixels, or 4x2), the same bits as the block
// path with the depth test in vectors.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "context_impl.hpp"
#include "simd.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// Which stamps each of the group's 8 triangles takes (stamps() below), in vectors: g.stamp 8 for a
// box 5 to 8 pixels wide from its first block, 4 for one at most 4 wide, 0 (the block path) for
// another width, a stamp reaching past the tile, or edge values a stamp's rows reach past int32
// (every value the rows reach, one step past the last included, stays below 2^31 otherwise). Its
// first stamp row (W = 4: the block row's even row at or above the box, so that a stamp's rows
// share a block row) and each edge's value at that stamp's first lane, less the top-left bias.
void TileJob::stamp_setup(SetupGroup& g, const i32x8* X, const i32x8* Y, const i32x8* A, const i32x8* B) const {
    const auto wide = [](i32x8 v) { return __builtin_convertvector(v, i64x8); };
    const auto abs64 = [](i64x8 v) { return v < 0 ? -v : v; };
    const i32x8 py0 = load8i(g.py0), py1 = load8i(g.py1), bx0 = load8i(g.bx0), by0 = load8i(g.by0);
    const i32x8 w = load8i(g.px1) - bx0;
    const i32x8 eight = (w >= 4) & (w < 8) & (bx0 + 7 <= tx1), four = (w < 4) & (bx0 + 3 <= tx1);
    const i32x8 y0 = eight ? py0 : by0 + ((py0 - by0) & ~1);
    const i64x8 rows = wide(py1 - y0 + (eight ? i32x8{} + 3 : i32x8{} + 4));  // + 2 + H
    const i32x8 sx = bx0 * subpixel + subpixel / 2, sy = y0 * subpixel + subpixel / 2;
    i32x8 fits = eight | four;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const i64x8 a = wide(A[i]), b = wide(B[i]);
        const i64x8 e = a * wide(sx - X[j]) + b * wide(sy - Y[j]) - wide(load8i(g.bias[i]));
        const i64x8 reach = abs64(e) + (abs64(a) * 7 + abs64(b) * rows) * subpixel;
        fits &= __builtin_convertvector(reach < (int64_t(1) << 31), i32x8);
        store8i(g.sev[i], __builtin_convertvector(e, i32x8));
    }
    store8i(g.stamp, fits & (eight ? i32x8{} + 8 : i32x8{} + 4));
    store8i(g.sy0, y0);
}

// A narrow triangle by stamps of 8 lanes whose depth and owner words lie side by side in memory:
// a box 5 to 8 pixels wide by rows of 8 pixels (W = 8: the row's two 4x4 blocks of the
// triangle's block grid), one at most 4 wide by 4x2 pixels (W = 4: two rows of one block column,
// both in one block row), as stamp_setup chose. Lane for lane the sums of the block path (each
// pixel's barycentrics from its block's corner, the same edge tests), so the same bits; only the
// order of a triangle's lanes in the stage differs, which no result depends on (lanes packed
// singly).
template <int W>
void TileJob::stamps(const SetupGroup& g, int t) {
    static_assert(W == 8 || W == 4);
    const int px0 = g.px0[t], px1 = g.px1[t], py1 = g.py1[t];
    const int bx0 = g.bx0[t], by0 = g.by0[t];
    // Lane k is pixel (bx0 + dx_k, y + dy_k) of the stamp at row y; its column in its block is
    // dx_k % 4.
    constexpr i32x8 dx = W == 8 ? i32x8{0, 1, 2, 3, 4, 5, 6, 7} : i32x8{0, 1, 2, 3, 0, 1, 2, 3};
    constexpr i32x8 dy = W == 8 ? i32x8{} : i32x8{0, 0, 0, 0, 1, 1, 1, 1};
    constexpr f32x8 dyf = W == 8 ? f32x8{} : f32x8{0, 0, 0, 0, 1, 1, 1, 1};
    constexpr f32x8 lx = {0, 1, 2, 3, 0, 1, 2, 3};
    constexpr int H = 8 / W;
    // Each lane's edge values (less the top-left bias), stepped from stamp to stamp in int32.
    const int y0 = g.sy0[t];
    const int py0 = g.py0[t];
    i32x8 ev[3], step[3];
    for (int i = 0; i < 3; ++i) {
        const int32_t A = g.A[i][t], B = g.B[i][t];
        ev[i] = g.sev[i][t] + (A * subpixel * dx + B * subpixel * dy);
        step[i] = i32x8{} + B * H * subpixel;
    }
    uint32_t cols = ((2u << (px1 - bx0)) - 1) & ~((1u << (px0 - bx0)) - 1);
    if (W == 4) cols |= cols << 4;
    const SetupGroup::Column<double> pa{g.pa, t}, pb{g.pb, t}, pc{g.pc, t};
    const SetupGroup::Column<float> dlx{g.dlx, t}, dly{g.dly, t};
    const float z0 = g.z[0][t], z1 = g.z[1][t], z2 = g.z[2][t];
    const float zmin = std::min(c.depth_near, c.depth_far), zmax = std::max(c.depth_near, c.depth_far);
    const bool less = c.func == DepthFunc::Less, write = c.depth_write;
    Stats& st = s.stats;
    st.blocks_tested += uint64_t(((py1 - by0) / 4 + 1) * (W / 4));
    const int T = c.fb.tile_size();
    const size_t stride = target.depth_stride;
    float* zrow = depth(bx0, y0);
    int32_t* orow = s.owner.data() + (y0 - ty0) * T + (bx0 - tx0);
    // A stamp's 8 words from rows starting at p (W = 4: two halves joined in registers; where the
    // second row lies outside the tile or the framebuffer, the first again: those lanes are never
    // covered, and store_stamp leaves that row alone), and back.
    const auto load_stamp = [](const auto* p, size_t row, bool second) SMASH_INLINE_LAMBDA {
        typedef std::remove_const_t<std::remove_pointer_t<decltype(p)>> Word;
        typedef Word w8 __attribute__((vector_size(32)));
        typedef Word w4 __attribute__((vector_size(16)));
        w8 v;
        if (W == 8) {
            std::memcpy(&v, p, sizeof v);
        } else {
            w4 a, b;
            std::memcpy(&a, p, sizeof a);
            std::memcpy(&b, p + (second ? row : 0), sizeof b);
            v = __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
        }
        return v;
    };
    const auto store_stamp = [](auto* p, size_t row, bool second, auto v) SMASH_INLINE_LAMBDA {
        if (W == 8) {
            std::memcpy(p, &v, sizeof v);
        } else {
            std::memcpy(p, &v, sizeof v / 2);
            if (second) std::memcpy(p + row, reinterpret_cast<const char*>(&v) + sizeof v / 2, sizeof v / 2);
        }
    };
    f32x8 base[3] = {};
    int block_row = by0 - 4;
    uint32_t shaded = 0;  // lanes of the block row left after the early test
    // The counts in registers, added to the Stats at the end (in memory they cost a load and a
    // store a row; flush, which make_room may call, reads none of them).
    uint32_t covered = 0, rejected = 0, blocks_shaded = 0;
    const auto count_shaded = [&] {
        blocks_shaded += W == 8 ? (shaded & 0xfu ? 1 : 0) + (shaded >> 4 ? 1 : 0) : (shaded ? 1 : 0);
    };
    bool staged = false;
    for (int y = y0; y <= py1; y += H, zrow += H * stride, orow += H * T) {
        const int by = by0 + ((y - by0) & ~3);
        if (by != block_row) {
            // A block row begins: each block's barycentrics at its first pixel centre, plus the
            // column offsets, as the block path sums them.
            count_shaded();
            shaded = 0;
            block_row = by;
            const double cx = bx0 + 0.5, cy = by + 0.5;
            for (int i = 0; i < 3; ++i) {
                const float la = float(pa[i] * cx + pb[i] * cy + pc[i]);
                const float lb = W == 8 ? float(pa[i] * (cx + 4) + pb[i] * cy + pc[i]) : la;
                base[i] = f32x8{la, la, la, la, lb, lb, lb, lb} + dlx[i] * lx;
            }
        }
        uint32_t in_box = cols;
        if (W == 4) in_box &= (y >= py0 ? 0x0fu : 0u) | (y + 1 <= py1 ? 0xf0u : 0u);
        const uint32_t cov = in_box & ~negative_lanes(ev[0] | ev[1] | ev[2]);
        for (int i = 0; i < 3; ++i) ev[i] += step[i];
        if (!cov) continue;
        covered += std::popcount(cov);
        const bool second = W == 4 && y + 1 <= ty1;
        const f32x8 ly = float(y - by) + dyf;
        const f32x8 m0 = base[0] + dly[0] * ly, m1 = base[1] + dly[1] * ly, m2 = base[2] + dly[2] * ly;
        f32x8 z = z0 + m1 * (z1 - z0) + m2 * (z2 - z0);
        z = z < zmin ? splat8(zmin) : z;
        z = zmax < z ? splat8(zmax) : z;
        const f32x8 zb = load_stamp(zrow, stride, second);
        i32x8 passv = (less ? z < zb : z <= zb) & lanes_of(cov);
        if (back_pass)
            if (const uint32_t ties = negative_lanes((z == zb) & lanes_of(cov)))
                passv = lanes_of(break_ties(
                    negative_lanes(passv), ties, bx0, y, [](int k) { return k % W; }, [](int k) { return k / W; },
                    g.order[t]));
        const uint32_t pass = negative_lanes(passv);
        rejected += std::popcount(cov & ~pass);
        if (!pass) continue;
        if (write) store_stamp(zrow, stride, second, passv ? z : zb);
        shaded |= pass;
        const int count = std::popcount(pass);
        make_room(g, t, count, staged);
        const int n = s.nlanes;
        stage8(n, pass, m0, m1, m2, z, (uint32_t(bx0) | uint32_t(y) << 16) + u32x8(dx | dy << 16));
        set_few_bits(s.mask.data(), unsigned(n), unsigned(count));
        if (overdraw)
            store_stamp(orow, size_t(T), second, replace_owners(load_stamp(orow, size_t(T), second), pass, n));
        s.nlanes = n + count;
    }
    count_shaded();
    st.fragments_covered += covered, st.fragments_early_z_rejected += rejected, st.blocks_shaded += blocks_shaded;
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
