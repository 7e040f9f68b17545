// bench/limits' loops for AVX2 (8 lanes; this file is compiled with -march=x86-64-v3).
#include <immintrin.h>

#include "kernels.hpp"

namespace smash::limits {
namespace {

constexpr int W = 8;
constexpr const char* kernels_name = "avx2";
typedef float VF __attribute__((vector_size(4 * W)));
typedef int32_t VI __attribute__((vector_size(4 * W)));

inline VI gather(const int32_t* base, VI i) { return (VI)_mm256_i32gather_epi32(base, (__m256i)i, 4); }
inline VF gatherf(const float* base, VI i) { return (VF)_mm256_i32gather_ps(base, (__m256i)i, 4); }
// base[i] and base[i + 1] of every lane by 64-bit gathers (half the elements of two 32-bit ones).
inline void gather_pair(const int32_t* base, VI i, VI& lo, VI& hi) {
    const __m256 g0 = (__m256)_mm256_i32gather_epi64((const long long*)base, _mm256_castsi256_si128((__m256i)i), 4);
    const __m256 g1 =
        (__m256)_mm256_i32gather_epi64((const long long*)base, _mm256_extracti128_si256((__m256i)i, 1), 4);
    // [lo0 lo1 lo4 lo5 | lo2 lo3 lo6 lo7] -> lanes in order
    lo = (VI)_mm256_permute4x64_epi64((__m256i)_mm256_shuffle_ps(g0, g1, 0x88), 0xD8);
    hi = (VI)_mm256_permute4x64_epi64((__m256i)_mm256_shuffle_ps(g0, g1, 0xDD), 0xD8);
}
// base[i] where lane mask m is set, src elsewhere.
inline VI gather_where(VI src, VI m, const int32_t* base, VI i) {
    return (VI)_mm256_mask_i32gather_epi32((__m256i)src, base, (__m256i)i, (__m256i)m, 4);
}
inline bool any_lane(VI m) { return _mm256_movemask_ps((__m256)m) != 0; }
// Perlin's p[i] and p[i + 1] (the doubled table: i < 511).
inline void perm_pair(const FragmentJob& j, VI i, VI& lo, VI& hi) { gather_pair(j.perm512, i, lo, hi); }
inline VF floor_f(VF x) { return (VF)_mm256_floor_ps((__m256)x); }
inline VF rsqrt_approx(VF x) { return (VF)_mm256_rsqrt_ps((__m256)x); }
inline void stream_store(float* p, VF v) { _mm256_stream_ps(p, (__m256)v); }
inline void stream_fence() { _mm_sfence(); }

// 8 lanes of RGBA and depth to 8 adjacent pixels: a 4x8 transpose (unpacks, then 128-bit
// permutes), four 32-byte stores, masked where the span is partial.
inline void store_pixels(const Framebuffer& fb, int32_t pixel, uint32_t mask, VF r, VF g, VF b, VF a, VF z) {
    const __m256 t0 = _mm256_unpacklo_ps((__m256)r, (__m256)g), t1 = _mm256_unpackhi_ps((__m256)r, (__m256)g);
    const __m256 t2 = _mm256_unpacklo_ps((__m256)b, (__m256)a), t3 = _mm256_unpackhi_ps((__m256)b, (__m256)a);
    auto pd = [](__m256 x) { return _mm256_castps_pd(x); };
    const __m256 u0 = _mm256_castpd_ps(_mm256_unpacklo_pd(pd(t0), pd(t2)));  // pixels 0, 4
    const __m256 u1 = _mm256_castpd_ps(_mm256_unpackhi_pd(pd(t0), pd(t2)));  // 1, 5
    const __m256 u2 = _mm256_castpd_ps(_mm256_unpacklo_pd(pd(t1), pd(t3)));  // 2, 6
    const __m256 u3 = _mm256_castpd_ps(_mm256_unpackhi_pd(pd(t1), pd(t3)));  // 3, 7
    const __m256 o[4] = {_mm256_permute2f128_ps(u0, u1, 0x20), _mm256_permute2f128_ps(u2, u3, 0x20),
                         _mm256_permute2f128_ps(u0, u1, 0x31), _mm256_permute2f128_ps(u2, u3, 0x31)};
    float* colour = fb.colour + int64_t(pixel) * 4;
    float* depth = fb.depth + pixel;
    if (mask == 0xFF) {
        for (int k = 0; k < 4; ++k) _mm256_storeu_ps(colour + 8 * k, o[k]);
        _mm256_storeu_ps(depth, (__m256)z);
    } else {
        const VI bit = {1, 2, 4, 8, 16, 32, 64, 128};
        const VI lanes = (bit & int32_t(mask)) != 0;
        for (int k = 0; k < 4; ++k) {  // o[k] holds pixels 2k and 2k + 1
            const VI m = {lanes[2 * k],     lanes[2 * k],     lanes[2 * k],     lanes[2 * k],
                          lanes[2 * k + 1], lanes[2 * k + 1], lanes[2 * k + 1], lanes[2 * k + 1]};
            _mm256_maskstore_ps(colour + 8 * k, (__m256i)m, o[k]);
        }
        _mm256_maskstore_ps(depth, (__m256i)lanes, (__m256)z);
    }
}

#include "kernels_body.hpp"

}  // namespace

const Kernels& kernels_avx2() { return kernels_table; }

}  // namespace smash::limits
