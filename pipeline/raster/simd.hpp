// The rasterizer's SIMD helpers, written with GCC's vector extensions so that each copy
// (raster/isa.hpp) takes its own instructions: 8-lane vectors, their loads, stores and masks, the
// 8x8 transpose, and lane packing by permutation.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "isa.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// Half a block's lanes as one vector (GCC vector extensions): 8 int32 or float lanes are one AVX2
// register; 8 int64 lanes one AVX-512 register or two AVX2 ones. Written as loops, GCC unrolled
// them into scalar code; 16-lane int32 vectors it spilled to the stack without 512-bit registers.
// The helpers take and return these by value, always inlined into the hot functions: GCC's note
// that such values pass differently with and without AVX-512 concerns no call that is made.
typedef int32_t i32x8 __attribute__((vector_size(32)));
typedef uint32_t u32x8 __attribute__((vector_size(32)));
typedef uint32_t u32x4 __attribute__((vector_size(16)));
typedef float f32x4 __attribute__((vector_size(16)));
typedef float f32x8 __attribute__((vector_size(32)));
typedef int64_t i64x8 __attribute__((vector_size(64)));
typedef uint64_t u64x8 __attribute__((vector_size(64)));
typedef double f64x4 __attribute__((vector_size(32)));
typedef int64_t i64x4 __attribute__((vector_size(32)));

// Bit k set where lane k of lo is negative, bit 8 + k where lane k of hi is: two movemasks with
// AVX; in the baseline each sign bit shifted to its bit, then the lanes ORed together by halving.
SMASH_INLINE uint32_t negative_lanes(i32x8 lo, i32x8 hi) {
#if SMASH_ISA >= 3
    return uint32_t(_mm256_movemask_ps(reinterpret_cast<__m256>(lo))) |
           uint32_t(_mm256_movemask_ps(reinterpret_cast<__m256>(hi))) << 8;
#else
    constexpr u32x8 bit = {0, 1, 2, 3, 4, 5, 6, 7};
    const u32x8 b = (reinterpret_cast<u32x8>(lo) >> 31) << bit | (reinterpret_cast<u32x8>(hi) >> 31) << (bit + 8);
    u32x4 h = __builtin_shufflevector(b, b, 0, 1, 2, 3) | __builtin_shufflevector(b, b, 4, 5, 6, 7);
    h |= __builtin_shufflevector(h, h, 2, 3, 0, 1);
    return h[0] | h[1];
#endif
}
SMASH_INLINE uint32_t negative_lanes(i32x8 v) { return negative_lanes(v, i32x8{}); }
SMASH_INLINE uint32_t negative_lanes(const i64x8& v) {
    const u32x8 narrowed = __builtin_convertvector(reinterpret_cast<u64x8>(v) >> 32, u32x8);
    return negative_lanes(reinterpret_cast<i32x8>(narrowed));
}

SMASH_INLINE f32x8 load8(const float* p) {
    f32x8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SMASH_INLINE void store8(float* p, f32x8 v) { std::memcpy(p, &v, sizeof v); }
SMASH_INLINE f32x8 splat8(float v) { return f32x8{} + v; }
SMASH_INLINE i32x8 load8i(const int32_t* p) {
    i32x8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SMASH_INLINE void store8i(int32_t* p, i32x8 v) { std::memcpy(p, &v, sizeof v); }
SMASH_INLINE i32x8 vmin(i32x8 a, i32x8 b) { return a < b ? a : b; }
SMASH_INLINE i32x8 vmax(i32x8 a, i32x8 b) { return a < b ? b : a; }
SMASH_INLINE i32x8 vabs(i32x8 a) { return a < 0 ? -a : a; }
SMASH_INLINE f64x4 vabs(f64x4 a) { return a < 0 ? -a : a; }
// Words 0 to N-1 of 8 rows of 8: w[j] lane t = r[t][j] (an 8x8 transpose, N = 8, or its first
// N columns).
template <int N>
SMASH_INLINE void transpose8(const f32x8* r, f32x8* w) {
    f32x8 t[8], u[8];
    for (int p = 0; p < 4; ++p) {
        t[2 * p] = __builtin_shufflevector(r[2 * p], r[2 * p + 1], 0, 8, 1, 9, 4, 12, 5, 13);
        t[2 * p + 1] = __builtin_shufflevector(r[2 * p], r[2 * p + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
    for (int p = 0; p < 2; ++p) {
        const f32x8 a = t[4 * p], b = t[4 * p + 1], c = t[4 * p + 2], d = t[4 * p + 3];
        u[4 * p] = __builtin_shufflevector(a, c, 0, 1, 8, 9, 4, 5, 12, 13);
        u[4 * p + 1] = __builtin_shufflevector(a, c, 2, 3, 10, 11, 6, 7, 14, 15);
        u[4 * p + 2] = __builtin_shufflevector(b, d, 0, 1, 8, 9, 4, 5, 12, 13);
        u[4 * p + 3] = __builtin_shufflevector(b, d, 2, 3, 10, 11, 6, 7, 14, 15);
    }
    for (int j = 0; j < 4; ++j) w[j] = __builtin_shufflevector(u[j], u[j + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    for (int j = 4; j < N; ++j) w[j] = __builtin_shufflevector(u[j - 4], u[j], 4, 5, 6, 7, 12, 13, 14, 15);
}

// Four floats or int32 from p, widened to doubles.
SMASH_INLINE f64x4 to_f64(const float* p) {
    f32x4 v;
    std::memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, f64x4);
}
SMASH_INLINE f64x4 to_f64(const int32_t* p) {
    typedef int32_t i32x4 __attribute__((vector_size(16)));
    i32x4 v;
    std::memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, f64x4);
}

// Lane k of the result: how many bits of the 8-bit mask m lie below bit k (where a set lane
// lands when the set lanes are packed).
constexpr auto rank_table = [] {
    std::array<std::array<int32_t, 8>, 256> t{};
    for (int m = 0; m < 256; ++m)
        for (int k = 0; k < 8; ++k) t[size_t(m)][size_t(k)] = std::popcount(unsigned(m) & ((1u << k) - 1));
    return t;
}();
SMASH_INLINE i32x8 lane_rank(uint32_t m8) {
    i32x8 v;
    std::memcpy(&v, rank_table[m8].data(), sizeof v);
    return v;
}

// -1 in the lanes of a half block whose bit is set in m.
SMASH_INLINE i32x8 lanes_of(uint32_t m) {
    constexpr i32x8 bit = {1 << 0, 1 << 1, 1 << 2, 1 << 3, 1 << 4, 1 << 5, 1 << 6, 1 << 7};
    return (int32_t(m) & bit) != 0;
}

// Lane indices of the set bits of an 8-bit mask, in order, then zeros: a compress by permutation.
constexpr auto compress_table = [] {
    std::array<std::array<int32_t, 8>, 256> t{};
    for (int m = 0; m < 256; ++m)
        for (int k = 0, n = 0; k < 8; ++k)
            if (m >> k & 1) t[size_t(m)][size_t(n++)] = k;
    return t;
}();
SMASH_INLINE i32x8 compress_indices(uint32_t m8) {
    i32x8 v;
    std::memcpy(&v, compress_table[m8].data(), sizeof v);
    return v;
}

// Sets bits [a, b) of a bit array.
inline void set_bits(uint32_t* words, int a, int b) {
    while (a < b) {
        const int bit = a % 32, n = std::min(32 - bit, b - a);
        words[a / 32] |= (n == 32 ? ~0u : (1u << n) - 1) << bit;
        a += n;
    }
}
// The same for at most 32 bits; words[a / 32 + 1] must exist.
SMASH_INLINE void set_few_bits(uint32_t* words, unsigned a, unsigned count) {
    const uint64_t bits = ((uint64_t(1) << count) - 1) << (a % 32);
    words[a / 32] |= uint32_t(bits);
    words[a / 32 + 1] |= uint32_t(bits >> 32);
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
