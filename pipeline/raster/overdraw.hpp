// The overdraw skip (ContextOptions::skip_overdraw): before a flush shades the stage, the lanes
// whose pixels (samples) later lanes of the stage cover again are dropped and the rest packed.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>

#include "simd.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// Packs the staged lanes whose mask bit is set to the front (in order), and moves the segments'
// first lanes with them: every staged lane is then live.
void TileJob::drop_overdrawn() {
    const int n = s.nlanes;
    // Live lanes before each mask word, then each segment's first lane after packing.
    std::array<int, stage_lanes / 32 + 1> before;
    before[0] = 0;
    for (int w = 0; w < (n + 31) / 32; ++w)
        before[size_t(w) + 1] = before[size_t(w)] + std::popcount(s.mask[size_t(w)]);
    for (int i = 0; i < s.nsegments; ++i) {
        ThreadScratch::Segment& seg = s.segments[size_t(i)];
        const int b = seg.begin;
        seg.begin = before[size_t(b / 32)] + std::popcount(s.mask[size_t(b / 32)] & ((1u << (b % 32)) - 1));
    }
    // In place, 8 lanes at a time: a store never reaches past the lanes already read.
    float* const l0 = s.lam[0].data();
    float* const l1 = s.lam[1].data();
    float* const l2 = s.lam[2].data();
    float* const zs = s.z.data();
    float* const ps = reinterpret_cast<float*>(s.pos.data());
    int live = 0;
    for (int r = 0; r < n; r += 8) {
        const uint32_t m8 = s.mask[size_t(r / 32)] >> (r % 32) & 0xffu;
        if (!m8) continue;
        const i32x8 idx = compress_indices(m8);
        for (float* a : {l0, l1, l2, zs, ps}) store8(a + live, __builtin_shuffle(load8(a + r), idx));
        if (pattern.count > 1) {  // multisampled: the lanes' samples move with them
            float* const sm = reinterpret_cast<float*>(s.smask.data());
            store8(sm + live, __builtin_shuffle(load8(sm + r), idx));
        }
        live += std::popcount(m8);
    }
    s.nlanes = live;
    s.mask.fill(0);
    set_bits(s.mask.data(), 0, live);
}

// Clears the mask bit of every staged lane that a later one covers again: the lanes that are not
// their pixel's owner (8 lanes at a time, each looking its pixel's owner up); how many.
int TileJob::keep_owned() {
    constexpr i32x8 iota = {0, 1, 2, 3, 4, 5, 6, 7};
    const int T = c.fb.tile_size();
    const int32_t* const own = s.owner.data();
    if (const int S = pattern.count; S > 1) {
        // Multisampled: owners per sample (rows of T per sample, as the sample buffers); a lane
        // is kept while it owns one of its samples. 8 lanes at a time, each sample's owners
        // gathered.
        int dropped = 0;
        for (int r = 0; r < s.nlanes; r += 8) {
            uint32_t& word = s.mask[size_t(r / 32)];
            const uint32_t had = word >> (r % 32) & 0xffu;
            if (!had) continue;
            i32x8 p, k8;
            std::memcpy(&p, s.pos.data() + r, sizeof p);
            std::memcpy(&k8, s.smask.data() + r, sizeof k8);
            const i32x8 lane = r + iota, valid = lanes_of(had);
            const i32x8 pix = valid ? ((p >> 16) - ty0) * (S * T) + ((p & 0xffff) - tx0) : i32x8{};
            i32x8 owns{};
            for (int k = 0; k < S; ++k) {
                const i32x8 at = pix + k * T;
#if SMASH_ISA >= 3
                const i32x8 owner =
                    reinterpret_cast<i32x8>(_mm256_i32gather_epi32(own, reinterpret_cast<__m256i>(at), 4));
#else
                const i32x8 owner = {own[at[0]], own[at[1]], own[at[2]], own[at[3]],
                                     own[at[4]], own[at[5]], own[at[6]], own[at[7]]};
#endif
                owns |= (owner == lane) & ((k8 & (1 << k)) != 0);
            }
            const uint32_t live = negative_lanes(owns & valid);
            dropped += std::popcount(had & ~live);
            word &= ~((had & ~live) << (r % 32));
        }
        return dropped;
    }
    int dropped = 0;
    for (int r = 0; r < s.nlanes; r += 8) {
        i32x8 p;
        std::memcpy(&p, s.pos.data() + r, sizeof p);
        const i32x8 lane = r + iota, valid = lane < s.nlanes;
        const i32x8 pix = valid ? ((p >> 16) - ty0) * T + ((p & 0xffff) - tx0) : i32x8{};
#if SMASH_ISA >= 3
        const i32x8 owner = reinterpret_cast<i32x8>(_mm256_i32gather_epi32(own, reinterpret_cast<__m256i>(pix), 4));
#else
        const i32x8 owner = {own[pix[0]], own[pix[1]], own[pix[2]], own[pix[3]],
                             own[pix[4]], own[pix[5]], own[pix[6]], own[pix[7]]};
#endif
        const uint32_t live = negative_lanes((owner == lane) & valid);
        uint32_t& word = s.mask[size_t(r / 32)];
        const uint32_t had = word >> (r % 32) & 0xffu;
        dropped += std::popcount(had & ~live);
        word &= ~((had & ~live) << (r % 32));
    }
    return dropped;
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
