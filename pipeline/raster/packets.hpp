// The vertex stage's transposes, by 8x8 transposes in registers: its interpolated words, SoA rows
// to AoS vertices (raster/copies.hpp: RowsToPackets), and a vertex array's components, AoS to the
// units' SoA rows (PacketsToRows). Copies only: every word keeps its bits.
#pragma once

#include <algorithm>
#include <cstddef>

#include "simd.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {

// Tiles of 8 vertices by 8 words: 8 row loads, the transpose, 8 stores of a vertex's 8 words.
// Where the word count is not a multiple of 8 the last tile takes words [words - 8, words),
// overlapping the one before (those words are written twice with the same bits), so no store
// touches a word outside a vertex's own. Vertices past the last whole tile, and vertices of fewer
// than 8 words, are copied a word at a time.
void rows_to_packets(const float* const* rows, int words, size_t count, float* out) {
    size_t i = 0;
    if (words >= 8)
        for (; i + 8 <= count; i += 8)
            for (int k0 = 0; k0 < words; k0 += 8) {
                const int k = std::min(k0, words - 8);
                f32x8 r[8], w[8];
                for (int j = 0; j < 8; ++j) r[j] = load8(rows[k + j] + i);
                transpose8<8>(r, w);
                for (int t = 0; t < 8; ++t) store8(out + (i + size_t(t)) * size_t(words) + size_t(k), w[t]);
            }
    for (; i < count; ++i)
        for (int k = 0; k < words; ++k) out[i * size_t(words) + size_t(k)] = rows[k][i];
}

// Tiles of 8 vertices: 8 loads of 8 floats (a vertex's components and what follows them), the
// transpose, `size` row stores. A tile is read this way only where its last vertex's 8 floats end
// at or before the last vertex's last component (so every float read lies inside the array the
// draw reads); the vertices after the last such tile are copied a component at a time.
void packets_to_rows(const float* in, size_t stride, int size, size_t count, float* out, size_t row) {
    size_t i = 0;
    if (count > 0 && size <= 8) {
        const size_t end = (count - 1) * stride + size_t(size);  // floats the array holds from `in`
        for (; i + 8 <= count && (i + 7) * stride + 8 <= end; i += 8) {
            f32x8 r[8], w[8];
            for (int j = 0; j < 8; ++j) r[j] = load8(in + (i + size_t(j)) * stride);
            transpose8<8>(r, w);
            for (int k = 0; k < size; ++k) store8(out + size_t(k) * row + i, w[k]);
        }
    }
    for (int k = 0; k < size; ++k)
        for (size_t j = i; j < count; ++j) out[size_t(k) * row + j] = in[j * stride + size_t(k)];
}

}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
