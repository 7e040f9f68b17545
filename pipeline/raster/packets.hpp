// The vertex stage's interpolated words, SoA rows to AoS vertices, by 8x8 transposes in registers
// (raster/copies.hpp: RowsToPackets). Copies only: every word keeps its bits.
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

}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
