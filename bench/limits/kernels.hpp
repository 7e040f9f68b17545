// The hand-written SIMD loops of bench/limits: the PEER_SCENE frame's clear, vertex shading and
// phong and marble fragment shading, as plain jobs over index ranges, in an AVX-512 copy
// (kernels_avx512.cpp) and an AVX2 copy (kernels_avx2.cpp) of one body (kernels_body.hpp).
// Plain data only: the copies are compiled for their instruction sets and share no inline code.
#pragma once

#include <cstdint>

namespace smash::limits {

// Inputs of one fragment lane, in a span's block (input k of lane l at [k * lanes + l]).
// Phong reads u, v and rho2; marble reads xm in the same three slots.
enum Input { nv_x, nv_y, nv_z, hv_x, hv_y, hv_z, ec_r, ec_g, ec_b, in_u, in_v, in_rho2, in_z, input_count };
constexpr int in_xm_x = in_u, in_xm_y = in_v, in_xm_z = in_rho2;

// RGBA32F colour (4 floats a pixel) and float depth, row-major, pixel index y * width + x.
struct Framebuffer {
    float* colour = nullptr;
    float* depth = nullptr;
    int width = 0, height = 0;
};

struct ClearJob {
    Framebuffer fb;
    int row_begin = 0, row_end = 0;
    float colour[4] = {0, 0, 0, 0};
    float depth = 1;
};

// The vertex shader of docs/peer-scene.md over vertices [begin, end) of the interleaved array
// (8 floats a vertex); outputs SoA, output k of vertex i at out[k * stride + i]: pd (4), nv (3),
// hv (3), ec (3), uv (2). Matrices column-major as GL's.
constexpr int vertex_output_count = 15;
struct VertexJob {
    const float* vertices = nullptr;
    int64_t count = 0, begin = 0, end = 0, stride = 0;
    float modelview[16], perspective[16], normal_matrix[9], light_position[3], light_color[3];
    float* out = nullptr;
};

// Spans [begin, end): span s covers pixels pixel[s] .. pixel[s] + lanes - 1 of one row, the lanes
// that mask[s] selects, with its inputs at inputs + s * input_count * lanes.
struct FragmentJob {
    const int32_t* pixel = nullptr;
    const uint32_t* mask = nullptr;
    const float* inputs = nullptr;
    int64_t begin = 0, end = 0;
    Framebuffer fb;
    // phong: the 256x256 kd and ks textures, 9 levels, RGBA8 words (R in the low byte), level k at
    // texels + level_offset[k].
    const uint32_t* kd_texels = nullptr;
    const uint32_t* ks_texels = nullptr;
    const int32_t* level_offset = nullptr;
    // marble: the 256-texel tables, Perlin's permutation doubled (512 entries) and as bytes, A's six distinct
    // entries (a00, a11, a22, a01, a02, a12) and the scale of xm.
    const uint32_t* kd_tab = nullptr;
    const uint32_t* ks_tab = nullptr;
    const int32_t* perm512 = nullptr;
    const uint8_t* perm_bytes = nullptr;  // the 256 entries as bytes, 64-byte aligned
    float marble_a[6] = {};
    float marble_scale = 4;
};

struct Kernels {
    const char* name;  // "avx512" or "avx2"
    int lanes;         // 16 or 8
    void (*clear)(const ClearJob&);
    void (*vertex)(const VertexJob&);
    void (*phong)(const FragmentJob&);
    void (*marble)(const FragmentJob&);
    // Reads every input of each lane and writes colour and depth: the memory floor of a fragment loop.
    void (*stream)(const FragmentJob&);
};

const Kernels& kernels_avx512();
const Kernels& kernels_avx2();

}  // namespace smash::limits
