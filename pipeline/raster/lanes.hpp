// A 4x4 block's lanes (lane k at column lane_x(k), row lane_y(k): context_impl.hpp) as tables
// and vectors: the lanes of a block's columns and rows, and half a block of a row-major buffer
// loaded and stored in lane order.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "context_impl.hpp"
#include "simd.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// Lane coordinates inside a block (see lane_x, lane_y), as tables the compiler can vectorise.
constexpr auto table(int (*f)(int)) {
    std::array<int32_t, block_lanes> t{};
    for (int k = 0; k < block_lanes; ++k) t[k] = f(k);
    return t;
}
constexpr std::array<int32_t, block_lanes> lx = table([](int k) { return lane_x(k); });
constexpr std::array<int32_t, block_lanes> ly = table([](int k) { return lane_y(k); });

// Lanes in column c / row r of a block.
constexpr uint32_t lanes_where(const std::array<int32_t, block_lanes>& t, int v) {
    uint32_t m = 0;
    for (int k = 0; k < block_lanes; ++k) m |= uint32_t(t[k] == v) << k;
    return m;
}
// Lanes whose column (row) in the block is in [lo, 3], or in [0, hi].
constexpr auto lanes_from(const std::array<int32_t, block_lanes>& t, bool up) {
    std::array<uint32_t, 4> m{};
    for (int v = 0; v < 4; ++v)
        for (int w = 0; w < 4; ++w)
            if (up ? w >= v : w <= v) m[v] |= lanes_where(t, w);
    return m;
}
constexpr auto columns_from = lanes_from(lx, true), columns_upto = lanes_from(lx, false);
constexpr auto rows_from = lanes_from(ly, true), rows_upto = lanes_from(ly, false);

// The lanes of a block inside [first, last] (block-relative; beyond 0..3 means all).
inline uint32_t span(const std::array<uint32_t, 4>& from, const std::array<uint32_t, 4>& upto, int first, int last) {
    return from[size_t(std::clamp(first, 0, 3))] & upto[size_t(std::clamp(last, 0, 3))];
}

// Lane coordinates of a block's halves as vectors.
constexpr f32x8 lane_xf[2] = {{0, 1, 0, 1, 2, 3, 2, 3}, {0, 1, 0, 1, 2, 3, 2, 3}};
constexpr f32x8 lane_yf[2] = {{0, 0, 1, 1, 0, 0, 1, 1}, {2, 2, 3, 3, 2, 2, 3, 3}};
constexpr i32x8 lane_xi[2] = {{0, 1, 0, 1, 2, 3, 2, 3}, {0, 1, 0, 1, 2, 3, 2, 3}};
constexpr i32x8 lane_yi[2] = {{0, 0, 1, 1, 0, 0, 1, 1}, {2, 2, 3, 3, 2, 2, 3, 3}};

// Half a 4x4 block of a row-major buffer in lane order: rows 2h and 2h + 1 are lanes 8h .. 8h + 7
// (lane k at row lane_y(k), column lane_x(k)), and back.
SMASH_INLINE f32x8 load_half_block(const float* p, size_t stride) {
    f32x4 r0, r1;
    std::memcpy(&r0, p, sizeof r0);
    std::memcpy(&r1, p + stride, sizeof r1);
    return __builtin_shufflevector(r0, r1, 0, 1, 4, 5, 2, 3, 6, 7);
}
SMASH_INLINE void store_half_block(float* p, size_t stride, f32x8 v) {
    const f32x4 r0 = __builtin_shufflevector(v, v, 0, 1, 4, 5), r1 = __builtin_shufflevector(v, v, 2, 3, 6, 7);
    std::memcpy(p, &r0, sizeof r0);
    std::memcpy(p + stride, &r1, sizeof r1);
}
constexpr bool lane_vectors_ok = [] {
    for (int k = 0; k < block_lanes; ++k)
        if (lane_xi[k / 8][k % 8] != lane_x(k) || lane_yi[k / 8][k % 8] != lane_y(k) ||
            lane_xf[k / 8][k % 8] != float(lane_x(k)) || lane_yf[k / 8][k % 8] != float(lane_y(k)))
            return false;
    return true;
}();
static_assert(lane_vectors_ok && lane_x(2) == 0 && lane_y(2) == 1 && lane_x(4) == 2 && lane_y(4) == 0 &&
                  lane_x(8) == 0 && lane_y(8) == 2,
              "the lane vectors and load_half_block's order");

// The same for int32 (owner indices).
SMASH_INLINE i32x8 load_half_block(const int32_t* p, size_t stride) {
    typedef int32_t i32x4 __attribute__((vector_size(16)));
    i32x4 r0, r1;
    std::memcpy(&r0, p, sizeof r0);
    std::memcpy(&r1, p + stride, sizeof r1);
    return __builtin_shufflevector(r0, r1, 0, 1, 4, 5, 2, 3, 6, 7);
}
SMASH_INLINE void store_half_block(int32_t* p, size_t stride, i32x8 v) {
    typedef int32_t i32x4 __attribute__((vector_size(16)));
    const i32x4 r0 = __builtin_shufflevector(v, v, 0, 1, 4, 5), r1 = __builtin_shufflevector(v, v, 2, 3, 6, 7);
    std::memcpy(p, &r0, sizeof r0);
    std::memcpy(p + stride, &r1, sizeof r1);
}

// A lane's position in its block, packed as the position word (x | y << 16), per half block.
constexpr u32x8 lane_pos8[2] = {u32x8(lane_xi[0] | lane_yi[0] << 16), u32x8(lane_xi[1] | lane_yi[1] << 16)};

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
