// bench/limits' loops for AVX-512 (16 lanes; this file is compiled with -march=x86-64-v4).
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
