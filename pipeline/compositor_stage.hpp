// The compositor stage: a shaded batch (ShadedBatch, compositor.hpp) through the scissor, the
// alpha test, the late depth test and blending or the colour mask into the tile, compiled with
// the rasterizer once per instruction set (raster/isa.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "compositor.hpp"
#include "context_impl.hpp"
#include "raster/depth_test.hpp"
#include "raster/simd.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// One tile's compositor: the live lanes of a shaded batch, in lane order (= submission order in
// the tile, so a pixel's fragments blend in the order they were drawn, for any thread count),
// through the scissor (for fragments whose shader moved them; the rasterizer covers only pixels
// inside it), the alpha test, the late depth test, and blending or the colour mask
// (compositor.hpp) into the tile's pixels. Built once per tile inside its TileJob
// (raster/rasterize.hpp); the flush (raster/shade.hpp) hands it each shaded batch.
struct Compositor {
    const CompositeState& state;
    TileTarget target;       // the tile's depth and colour
    int tx0, ty0, tx1, ty1;  // the whole tile (writes stay inside it)
    int sx0, sy0, sx1, sy1;  // the scissor rectangle inside the tile, inclusive (state.scissor)
    DepthFunc func;
    bool late_test;  // depth tested here, after shading (not early)
    bool depth_write;
    int samples = 1;  // multisampled: the blend, the depth test and the mask per sample

    float* depth(int x, int y) const { return target.depth + size_t(y - ty0) * target.depth_stride + size_t(x - tx0); }
    float* color(int x, int y) const {
        return target.color + size_t(y - ty0) * target.color_stride + 4 * size_t(x - tx0);
    }

    void composite(const ShadedBatch& b, Stats& st) const;
    void composite_samples(const ShadedBatch& b, Stats& st) const;
    void replace_samples(const ShadedBatch& b, Stats& st) const;
};

// The RGBA of 8 lanes (from i on; alpha 1 without ca) transposed into one 16-byte pixel each.
SMASH_INLINE void rgba8(const float* cr, const float* cg, const float* cb, const float* ca, size_t i, f32x4* px) {
    const f32x8 r = load8(cr + i), gr = load8(cg + i), bl = load8(cb + i), a = ca ? load8(ca + i) : splat8(1);
    const f32x8 rg0 = __builtin_shufflevector(r, gr, 0, 8, 1, 9, 4, 12, 5, 13);
    const f32x8 rg1 = __builtin_shufflevector(r, gr, 2, 10, 3, 11, 6, 14, 7, 15);
    const f32x8 ba0 = __builtin_shufflevector(bl, a, 0, 8, 1, 9, 4, 12, 5, 13);
    const f32x8 ba1 = __builtin_shufflevector(bl, a, 2, 10, 3, 11, 6, 14, 7, 15);
    const f32x8 p[4] = {__builtin_shufflevector(rg0, ba0, 0, 1, 8, 9, 4, 5, 12, 13),
                        __builtin_shufflevector(rg0, ba0, 2, 3, 10, 11, 6, 7, 14, 15),
                        __builtin_shufflevector(rg1, ba1, 0, 1, 8, 9, 4, 5, 12, 13),
                        __builtin_shufflevector(rg1, ba1, 2, 3, 10, 11, 6, 7, 14, 15)};
    for (int k = 0; k < 8; ++k)  // lane k: half k / 4 of p[k % 4]
        px[k] = k < 4 ? __builtin_shufflevector(p[k % 4], p[k % 4], 0, 1, 2, 3)
                      : __builtin_shufflevector(p[k % 4], p[k % 4], 4, 5, 6, 7);
}

typedef float f32x16 __attribute__((vector_size(64)));
// Bit k of a 4-bit sample mask as bits 4k .. 4k + 3: a store mask of 16 floats, 4 per sample.
constexpr auto spread4 = [] {
    std::array<uint16_t, 16> t{};
    for (uint32_t m = 0; m < 16; ++m)
        for (int k = 0; k < 4; ++k)
            if (m >> k & 1) t[m] |= uint16_t(0xfu << (4 * k));
    return t;
}();

// Multisampled, where every live lane replaces its covered samples' colour where it was
// rasterized (no blending, mask or alpha test, depth tested early, the position not moved): 8
// lanes' colours transposed at once, then a store per 4 samples of a pixel. The same
// values as composite_samples' lane by lane (a copy of the shaded words).
void Compositor::replace_samples(const ShadedBatch& b, Stats& st) const {
    const int S = samples;
    alignas(16) f32x4 px[8];
    uint64_t written = 0, samples_out = 0, failed = 0;
    for (size_t word = 0; word < (b.n + 31) / 32; ++word)
        for (int q = 0; q < 4; ++q) {
            const uint32_t m8 = b.mask[word] >> (8 * q) & 0xffu;
            if (!m8) continue;
            const size_t i0 = word * 32 + size_t(8 * q);
            rgba8(b.rgba[0], b.rgba[1], b.rgba[2], b.rgba[3], i0, px);
            for (uint32_t m = m8; m; m &= m - 1) {
                const int l = std::countr_zero(m);
                const size_t i = i0 + size_t(l);
                const uint32_t p = b.pos[i], k8 = b.smask[i];
                float* const at = target.sample_rgba(int(p & 0xffff) - tx0, int(p >> 16) - ty0, 0, S);
                // A pixel's samples lie side by side: 4 of them are one 64-byte store, masked to
                // the covered ones in the AVX-512 copy, whole where all are covered elsewhere.
                const f32x16 v4 = __builtin_shufflevector(px[l], px[l], 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3);
                for (int k0 = 0; k0 < S; k0 += 4) {
                    const uint32_t k4 = k8 >> k0 & 0xfu;
#if SMASH_ISA >= 4
                    if (k4) _mm512_mask_storeu_ps(at + 4 * k0, __mmask16(spread4[k4]), reinterpret_cast<__m512>(v4));
#else
                    if (k4 == 0xfu) {
                        std::memcpy(at + 4 * k0, &v4, sizeof v4);
                    } else {
                        for (uint32_t k = k4; k; k &= k - 1)
                            std::memcpy(at + 4 * (k0 + std::countr_zero(k)), &px[l], sizeof px[l]);
                    }
#endif
                }
                written += k8 != 0, failed += k8 == 0;
                samples_out += uint64_t(std::popcount(k8));
            }
        }
    st.fragments_written += written;
    st.fragments_depth_failed += failed;
    st.samples_written += samples_out;
}

// Multisampled: each live lane (one fragment: a pixel and a triangle, shaded once) through the
// scissor and the alpha test once, then the depth test and the blend or the mask at each of its
// samples, in lane order.
void Compositor::composite_samples(const ShadedBatch& b, Stats& st) const {
    const int S = samples;
    const bool replace = state.replaces();
    if (replace && !b.moved && !late_test) return replace_samples(b, st);
    for (size_t word = 0; word < (b.n + 31) / 32; ++word)
        for (uint32_t m = b.mask[word]; m; m &= m - 1) {
            const size_t i = word * 32 + size_t(std::countr_zero(m));
            int x = int(b.pos[i] & 0xffff), y = int(b.pos[i] >> 16);
            if (b.moved) {
                const uint32_t p = std::bit_cast<uint32_t>(b.moved[i]);
                x = int(p & 0xffff), y = int(p >> 16);
                if (x < tx0 || x > tx1 || y < ty0 || y > ty1) continue;
                if (state.scissor && (x < sx0 || x > sx1 || y < sy0 || y > sy1)) continue;
            }
            const float s[4] = {b.rgba[0][i], b.rgba[1][i], b.rgba[2][i], b.rgba[3] ? b.rgba[3][i] : 1.0f};
            if (state.alpha_test && !(s[3] >= state.alpha_ref)) continue;
            const size_t at = target.sample_at(x - tx0, y - ty0, 0, S), next = target.sample_stride;
            float* const rgba = target.sample_rgba(x - tx0, y - ty0, 0, S);  // its samples side by side
            uint32_t written = 0;
            for (uint32_t k = b.smask[i]; k; k &= k - 1) {
                const int q = std::countr_zero(k);
                if (late_test) {
                    float* const zs = target.sample_depth + at + size_t(q) * next;
                    const float z = std::clamp(b.sz ? b.sz[i * size_t(S) + size_t(q)] : b.z[i], 0.0f, 1.0f);
                    if (!depth_pass(func, z, *zs)) continue;
                    if (depth_write) *zs = z;
                }
                float* px = rgba + 4 * q;
                if (replace) {
                    px[0] = s[0], px[1] = s[1], px[2] = s[2], px[3] = s[3];
                } else {
                    composite_pixel(state, s, px);
                }
                written |= 1u << q;
            }
            if (!written) {
                ++st.fragments_depth_failed;
                continue;
            }
            ++st.fragments_written;
            st.samples_written += uint64_t(std::popcount(written));
        }
}

void Compositor::composite(const ShadedBatch& b, Stats& st) const {
    if (samples > 1) return composite_samples(b, st);
    const float* cr = b.rgba[0];
    const float* cg = b.rgba[1];
    const float* cb = b.rgba[2];
    const float* ca = b.rgba[3];
    const bool replace = state.replaces();
    // Every live lane is written where it was rasterized, its colour replacing the pixel's.
    const bool whole = !b.moved && !late_test && replace;
    // The live lanes of m8 from batch lane i0 on, one by one.
    const auto some = [&](uint32_t m8, size_t i0) {
        for (uint32_t m = m8; m; m &= m - 1) {
            const size_t i = i0 + std::countr_zero(m);
            int x = int(b.pos[i] & 0xffff), y = int(b.pos[i] >> 16);
            if (b.moved) {
                const uint32_t p = std::bit_cast<uint32_t>(b.moved[i]);
                x = int(p & 0xffff), y = int(p >> 16);
                if (x < tx0 || x > tx1 || y < ty0 || y > ty1) continue;  // fragments stay in their tile
                if (state.scissor && (x < sx0 || x > sx1 || y < sy0 || y > sy1)) continue;
            }
            // Not (alpha >= ref): NaN fails too, as GL's GL_GEQUAL.
            if (state.alpha_test && !((ca ? ca[i] : 1.0f) >= state.alpha_ref)) continue;
            if (late_test) {
                float* zb = depth(x, y);
                const float z = std::clamp(b.z[i], 0.0f, 1.0f);
                if (!depth_pass(func, z, *zb)) {
                    ++st.fragments_depth_failed;
                    continue;
                }
                if (depth_write) *zb = z;
            }
            float* px = color(x, y);
            if (replace) {
                px[0] = cr[i], px[1] = cg[i], px[2] = cb[i], px[3] = ca ? ca[i] : 1.0f;
            } else {
                const float s[4] = {cr[i], cg[i], cb[i], ca ? ca[i] : 1.0f};
                composite_pixel(state, s, px);
            }
            ++st.fragments_written;
        }
    };
    for (size_t word = 0; word < (b.n + 31) / 32; ++word) {
        // In lane order, 8 at a time: all 8 live (and written whole), their colours transposed to
        // RGBA, one 16-byte store each; otherwise lane by lane.
        for (int q = 0; q < 4; ++q) {
            const uint32_t m8 = b.mask[word] >> (8 * q) & 0xffu;
            if (m8 != 0xffu || !whole) {
                if (m8) some(m8, word * 32 + size_t(8 * q));
                continue;
            }
            const size_t i = word * 32 + size_t(8 * q);
            alignas(16) f32x4 px[8];
            rgba8(cr, cg, cb, ca, i, px);
            for (int k = 0; k < 8; ++k) {
                const uint32_t lp = b.pos[i + size_t(k)];
                std::memcpy(color(int(lp & 0xffff), int(lp >> 16)), &px[k], sizeof px[k]);
            }
            st.fragments_written += 8;
        }
    }
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
