// bench/limits' loops for AVX-512 (16 lanes; this file is compiled with -march=x86-64-v4 -mavx512vbmi).
#include <immintrin.h>

#include "kernels.hpp"

namespace smash::limits {
namespace {

constexpr int W = 16;
constexpr const char* kernels_name = "avx512";
typedef float VF __attribute__((vector_size(4 * W)));
typedef int32_t VI __attribute__((vector_size(4 * W)));

inline VI gather(const int32_t* base, VI i) { return (VI)_mm512_i32gather_epi32((__m512i)i, base, 4); }
inline VF gatherf(const float* base, VI i) { return (VF)_mm512_i32gather_ps((__m512i)i, base, 4); }
// base[i] and base[i + 1] of every lane by 64-bit gathers (half the elements of two 32-bit ones).
inline void gather_pair(const int32_t* base, VI i, VI& lo, VI& hi) {
    const __m512i g0 = _mm512_i32gather_epi64(_mm512_castsi512_si256((__m512i)i), base, 4);
    const __m512i g1 = _mm512_i32gather_epi64(_mm512_extracti64x4_epi64((__m512i)i, 1), base, 4);
    const __m512i even = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
    lo = (VI)_mm512_permutex2var_epi32(g0, even, g1);
    hi = (VI)_mm512_permutex2var_epi32(g0, _mm512_add_epi32(even, _mm512_set1_epi32(1)), g1);
}
// base[i] where lane mask m is set, src elsewhere.
inline VI gather_where(VI src, VI m, const int32_t* base, VI i) {
    return (VI)_mm512_mask_i32gather_epi32((__m512i)src, _mm512_test_epi32_mask((__m512i)m, (__m512i)m), (__m512i)i,
                                           base, 4);
}
inline bool any_lane(VI m) { return _mm512_test_epi32_mask((__m512i)m, (__m512i)m) != 0; }

// Perlin's p[i & 255] and p[(i + 1) & 255] without gathers: the 256 entries are bytes, four
// registers of them, and one vpermi2b pair (AVX512-VBMI) looks up 64 byte indices at once: the
// lanes' i in bytes 0-15, i + 1 in bytes 16-31; bit 7 of an index picks the upper half's lookup.
inline void perm_pair(const FragmentJob& j, VI i, VI& lo, VI& hi) {
    const __m512i* t = (const __m512i*)j.perm_bytes;
    const __m128i b0 = _mm512_cvtepi32_epi8((__m512i)i), b1 = _mm512_cvtepi32_epi8((__m512i)(i + 1));
    const __m512i idx = _mm512_inserti32x4(_mm512_castsi128_si512(b0), b1, 1);
    const __m512i low = _mm512_permutex2var_epi8(_mm512_loadu_si512(t), idx, _mm512_loadu_si512(t + 1));
    const __m512i high = _mm512_permutex2var_epi8(_mm512_loadu_si512(t + 2), idx, _mm512_loadu_si512(t + 3));
    const __m512i v = _mm512_mask_blend_epi8(_mm512_movepi8_mask(idx), low, high);
    lo = (VI)_mm512_cvtepu8_epi32(_mm512_castsi512_si128(v));
    hi = (VI)_mm512_cvtepu8_epi32(_mm512_extracti32x4_epi32(v, 1));
}
inline VF floor_f(VF x) { return (VF)_mm512_roundscale_ps((__m512)x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); }
inline VF rsqrt_approx(VF x) { return (VF)_mm512_rsqrt14_ps((__m512)x); }
inline void stream_store(float* p, VF v) { _mm512_stream_ps(p, (__m512)v); }
inline void stream_fence() { _mm_sfence(); }

// 16 lanes of RGBA and depth to 16 adjacent pixels: a 4x16 transpose (unpacks, then 128-bit
// shuffles), four 64-byte stores, masked where the span is partial.
inline void store_pixels(const Framebuffer& fb, int32_t pixel, uint32_t mask, VF r, VF g, VF b, VF a, VF z) {
    const __m512 t0 = _mm512_unpacklo_ps((__m512)r, (__m512)g), t1 = _mm512_unpackhi_ps((__m512)r, (__m512)g);
    const __m512 t2 = _mm512_unpacklo_ps((__m512)b, (__m512)a), t3 = _mm512_unpackhi_ps((__m512)b, (__m512)a);
    auto pd = [](__m512 x) { return _mm512_castps_pd(x); };
    const __m512 u0 = _mm512_castpd_ps(_mm512_unpacklo_pd(pd(t0), pd(t2)));  // pixels 0, 4, 8, 12
    const __m512 u1 = _mm512_castpd_ps(_mm512_unpackhi_pd(pd(t0), pd(t2)));  // 1, 5, 9, 13
    const __m512 u2 = _mm512_castpd_ps(_mm512_unpacklo_pd(pd(t1), pd(t3)));  // 2, 6, 10, 14
    const __m512 u3 = _mm512_castpd_ps(_mm512_unpackhi_pd(pd(t1), pd(t3)));  // 3, 7, 11, 15
    const __m512 v0 = _mm512_shuffle_f32x4(u0, u1, 0x44), v1 = _mm512_shuffle_f32x4(u0, u1, 0xEE);
    const __m512 v2 = _mm512_shuffle_f32x4(u2, u3, 0x44), v3 = _mm512_shuffle_f32x4(u2, u3, 0xEE);
    const __m512 o[4] = {_mm512_shuffle_f32x4(v0, v2, 0x88), _mm512_shuffle_f32x4(v0, v2, 0xDD),
                         _mm512_shuffle_f32x4(v1, v3, 0x88), _mm512_shuffle_f32x4(v1, v3, 0xDD)};
    float* colour = fb.colour + int64_t(pixel) * 4;
    float* depth = fb.depth + pixel;
    if (mask == 0xFFFF) {
        for (int k = 0; k < 4; ++k) _mm512_storeu_ps(colour + 16 * k, o[k]);
        _mm512_storeu_ps(depth, (__m512)z);
    } else {
        for (int k = 0; k < 4; ++k)
            if (const uint32_t m = _pdep_u32((mask >> (4 * k)) & 15, 0x1111) * 15)
                _mm512_mask_storeu_ps(colour + 16 * k, __mmask16(m), o[k]);
        _mm512_mask_storeu_ps(depth, __mmask16(mask), (__m512)z);
    }
}

#include "kernels_body.hpp"

}  // namespace

const Kernels& kernels_avx512() { return kernels_table; }

}  // namespace smash::limits
