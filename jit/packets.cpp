#include "packets.hpp"

#include <immintrin.h>

#include <algorithm>

// Each tile is G packets by G words: G row loads, the transpose, G row stores. A packet whose word
// count is not a multiple of G takes its last tile at words [words - G, words), overlapping the one
// before: those words are copied twice, with the same bits, and no load or store needs a mask or
// touches a word outside the packet. Packets left over after the last whole tile (fewer than G),
// and packets of fewer than 4 words, are copied one word at a time.

namespace smash::jit {

namespace {

const float* as_floats(const uint32_t* p) { return reinterpret_cast<const float*>(p); }
float* as_floats(uint32_t* p) { return reinterpret_cast<float*>(p); }

// ---- SSE: 4 x 4 ----

size_t sse_to_rows(const uint32_t* in, size_t in_stride, int words, size_t first, size_t count, uint32_t* rows,
                   size_t row_stride) {
    size_t l = first;
    for (; l + 4 <= count; l += 4)
        for (int k0 = 0; k0 < words; k0 += 4) {
            const int k = std::min(k0, words - 4);
            const uint32_t* p = in + l * in_stride + k;
            __m128 r0 = _mm_loadu_ps(as_floats(p)), r1 = _mm_loadu_ps(as_floats(p + in_stride)),
                   r2 = _mm_loadu_ps(as_floats(p + 2 * in_stride)), r3 = _mm_loadu_ps(as_floats(p + 3 * in_stride));
            _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
            float* q = as_floats(rows + k * row_stride + l);
            _mm_storeu_ps(q, r0);
            _mm_storeu_ps(q + row_stride, r1);
            _mm_storeu_ps(q + 2 * row_stride, r2);
            _mm_storeu_ps(q + 3 * row_stride, r3);
        }
    return l;
}

size_t sse_to_packets(const uint32_t* rows, size_t row_stride, int words, size_t first, size_t count, uint32_t* out,
                      size_t out_stride) {
    size_t l = first;
    for (; l + 4 <= count; l += 4)
        for (int k0 = 0; k0 < words; k0 += 4) {
            const int k = std::min(k0, words - 4);
            const float* q = as_floats(rows + k * row_stride + l);
            __m128 r0 = _mm_loadu_ps(q), r1 = _mm_loadu_ps(q + row_stride), r2 = _mm_loadu_ps(q + 2 * row_stride),
                   r3 = _mm_loadu_ps(q + 3 * row_stride);
            _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
            uint32_t* p = out + l * out_stride + k;
            _mm_storeu_ps(as_floats(p), r0);
            _mm_storeu_ps(as_floats(p + out_stride), r1);
            _mm_storeu_ps(as_floats(p + 2 * out_stride), r2);
            _mm_storeu_ps(as_floats(p + 3 * out_stride), r3);
        }
    return l;
}

// ---- AVX2: 8 x 8 ----

#pragma GCC push_options
#pragma GCC target("avx2")

// r[i] = row i's 8 words in, column i's out: unpacks of pairs, shuffles of quads (both within
// 128-bit halves), then the halves exchanged: 24 shuffles for 64 words.
inline __attribute__((always_inline)) void transpose8(__m256 r[8]) {
    __m256 t[8], s[8];
    for (int i = 0; i < 8; i += 2) {
        t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]);
        t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
    }
    for (int i = 0; i < 8; i += 4) {
        s[i] = _mm256_shuffle_ps(t[i], t[i + 2], 0x44);
        s[i + 1] = _mm256_shuffle_ps(t[i], t[i + 2], 0xee);
        s[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], 0x44);
        s[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], 0xee);
    }
    for (int i = 0; i < 4; ++i) {
        r[i] = _mm256_permute2f128_ps(s[i], s[i + 4], 0x20);
        r[i + 4] = _mm256_permute2f128_ps(s[i], s[i + 4], 0x31);
    }
}

size_t avx2_to_rows(const uint32_t* in, size_t in_stride, int words, size_t first, size_t count, uint32_t* rows,
                    size_t row_stride) {
    size_t l = first;
    for (; l + 8 <= count; l += 8)
        for (int k0 = 0; k0 < words; k0 += 8) {
            const int k = std::min(k0, words - 8);
            const float* p = as_floats(in + l * in_stride + k);
            __m256 r[8];
            for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_ps(p + i * in_stride);
            transpose8(r);
            float* q = as_floats(rows + k * row_stride + l);
            for (int i = 0; i < 8; ++i) _mm256_storeu_ps(q + i * row_stride, r[i]);
        }
    return l;
}

size_t avx2_to_packets(const uint32_t* rows, size_t row_stride, int words, size_t first, size_t count, uint32_t* out,
                       size_t out_stride) {
    size_t l = first;
    for (; l + 8 <= count; l += 8)
        for (int k0 = 0; k0 < words; k0 += 8) {
            const int k = std::min(k0, words - 8);
            const float* q = as_floats(rows + k * row_stride + l);
            __m256 r[8];
            for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_ps(q + i * row_stride);
            transpose8(r);
            float* p = as_floats(out + l * out_stride + k);
            for (int i = 0; i < 8; ++i) _mm256_storeu_ps(p + i * out_stride, r[i]);
        }
    return l;
}

#pragma GCC pop_options

// ---- AVX-512: 16 packets x 8 words, two 8 x 8 transposes side by side ----

#pragma GCC push_options
#pragma GCC target("avx512f")
// GCC 12's AVX-512 intrinsics start their results from _mm512_undefined_ps(), which its
// -Wmaybe-uninitialized reports in every caller; nothing here reads an undefined lane.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// r[i] holds packet i's 8 words in its low half and packet i + 8's in its high half; out, r[j]
// holds word j of packets 0-15, a row. The AVX2 transpose in each half, its last step one
// two-source permute: 24 shuffles for 128 words (the AVX2 tiles take 48).
inline __attribute__((always_inline)) void transpose8x2(__m512 r[8]) {
    __m512 t[8], s[8];
    for (int i = 0; i < 8; i += 2) {
        t[i] = _mm512_unpacklo_ps(r[i], r[i + 1]);
        t[i + 1] = _mm512_unpackhi_ps(r[i], r[i + 1]);
    }
    for (int i = 0; i < 8; i += 4) {
        s[i] = _mm512_shuffle_ps(t[i], t[i + 2], 0x44);
        s[i + 1] = _mm512_shuffle_ps(t[i], t[i + 2], 0xee);
        s[i + 2] = _mm512_shuffle_ps(t[i + 1], t[i + 3], 0x44);
        s[i + 3] = _mm512_shuffle_ps(t[i + 1], t[i + 3], 0xee);
    }
    const __m512i low = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
    const __m512i high = _mm512_setr_epi32(4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31);
    for (int i = 0; i < 4; ++i) {
        r[i] = _mm512_permutex2var_ps(s[i], low, s[i + 4]);
        r[i + 4] = _mm512_permutex2var_ps(s[i], high, s[i + 4]);
    }
}

// The 256-bit halves through AVX-512F's 64-bit forms (the 32-bit ones are AVX-512DQ): moves, so
// every bit is kept.
inline __attribute__((always_inline)) __m512 halves(__m256 low, __m256 high) {
    return _mm512_castpd_ps(
        _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_castps_pd(low)), _mm256_castps_pd(high), 1));
}
inline __attribute__((always_inline)) __m256 high_half(__m512 v) {
    return _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1));
}

size_t avx512_to_rows(const uint32_t* in, size_t in_stride, int words, size_t count, uint32_t* rows,
                      size_t row_stride) {
    size_t l = 0;
    for (; l + 16 <= count; l += 16)
        for (int k0 = 0; k0 < words; k0 += 8) {
            const int k = std::min(k0, words - 8);
            const float* p = as_floats(in + l * in_stride + k);
            __m512 r[8];
            for (int i = 0; i < 8; ++i)
                r[i] = halves(_mm256_loadu_ps(p + i * in_stride), _mm256_loadu_ps(p + (i + 8) * in_stride));
            transpose8x2(r);
            float* q = as_floats(rows + k * row_stride + l);
            for (int i = 0; i < 8; ++i) _mm512_storeu_ps(q + i * row_stride, r[i]);
        }
    return l;
}

size_t avx512_to_packets(const uint32_t* rows, size_t row_stride, int words, size_t count, uint32_t* out,
                         size_t out_stride) {
    size_t l = 0;
    for (; l + 16 <= count; l += 16)
        for (int k0 = 0; k0 < words; k0 += 8) {
            const int k = std::min(k0, words - 8);
            const float* q = as_floats(rows + k * row_stride + l);
            __m512 r[8];
            for (int i = 0; i < 8; ++i) r[i] = _mm512_loadu_ps(q + i * row_stride);
            transpose8x2(r);
            float* p = as_floats(out + l * out_stride + k);
            for (int i = 0; i < 8; ++i) {
                _mm256_storeu_ps(p + i * out_stride, _mm512_castps512_ps256(r[i]));
                _mm256_storeu_ps(p + (i + 8) * out_stride, high_half(r[i]));
            }
        }
    return l;
}

#pragma GCC diagnostic pop
#pragma GCC pop_options

}  // namespace

void packets_to_rows(PacketTiles tiles, const uint32_t* in, size_t in_stride, int words, size_t count, uint32_t* rows,
                     size_t row_stride) {
    size_t l = 0;
    if (words >= 8) {
        if (tiles == PacketTiles::Avx512x16) l = avx512_to_rows(in, in_stride, words, count, rows, row_stride);
        if (tiles != PacketTiles::Sse4x4) l = avx2_to_rows(in, in_stride, words, l, count, rows, row_stride);
    }
    if (words >= 4) l = sse_to_rows(in, in_stride, words, l, count, rows, row_stride);
    for (; l < count; ++l)
        for (int k = 0; k < words; ++k) rows[k * row_stride + l] = in[l * in_stride + k];
}

void rows_to_packets(PacketTiles tiles, const uint32_t* rows, size_t row_stride, int words, size_t count, uint32_t* out,
                     size_t out_stride) {
    size_t l = 0;
    if (words >= 8) {
        if (tiles == PacketTiles::Avx512x16) l = avx512_to_packets(rows, row_stride, words, count, out, out_stride);
        if (tiles != PacketTiles::Sse4x4) l = avx2_to_packets(rows, row_stride, words, l, count, out, out_stride);
    }
    if (words >= 4) l = sse_to_packets(rows, row_stride, words, l, count, out, out_stride);
    for (; l < count; ++l)
        for (int k = 0; k < words; ++k) out[l * out_stride + k] = rows[k * row_stride + l];
}

}  // namespace smash::jit
