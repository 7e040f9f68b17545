// Internal: packets (a packet's words consecutive, packets a stride apart) to structure-of-arrays
// rows and back, through square tiles transposed in SIMD registers. Copies only: every word keeps
// its bits.
#pragma once

#include <cstddef>
#include <cstdint>

namespace smash::jit {

// Which tiles the copies use: 16 packets x 8 words in AVX-512 registers (two 8 x 8 transposes side
// by side), 8 x 8 in AVX2 registers, or 4 x 4 in SSE registers. Packets past the last whole tile
// take the next narrower one.
enum class PacketTiles : uint8_t { Sse4x4, Avx2x8, Avx512x16 };

// rows[k * row_stride + l] = in[l * in_stride + k] for packets l < count and words k < words.
void packets_to_rows(PacketTiles tiles, const uint32_t* in, size_t in_stride, int words, size_t count, uint32_t* rows,
                     size_t row_stride);
// out[l * out_stride + k] = rows[k * row_stride + l]; the words of `out` beyond `words` in each
// packet are left as they are.
void rows_to_packets(PacketTiles tiles, const uint32_t* rows, size_t row_stride, int words, size_t count, uint32_t* out,
                     size_t out_stride);

}  // namespace smash::jit
