// The compositor's per-pixel state beside the depth test: GL's blend equations and factors, the
// colour write mask and the scissor rectangle (Context::blend, ... and smBlendFunc, ... in sm.h).
#pragma once

#include <cstdint>

namespace smash::pipeline {

// How the weighted source (the fragment's colour) and destination (the framebuffer's) combine,
// per channel: Add s*S + d*D, Subtract s*S - d*D, ReverseSubtract d*D - s*S, Min min(s, d) and
// Max max(s, d) (these two ignore the factors, as GL's). Min and max follow smash's rule for the
// shader ops: the non-NaN operand wins, min(-0, +0) = -0 (docs/precision.md).
enum class BlendEquation : uint8_t { Add, Subtract, ReverseSubtract, Min, Max };

// A factor S or D: s = the source RGBA, d = the destination's, c = the blend constant. For the
// colour channels the factor is per channel (SrcColor: s_r for red ...); for alpha the alpha of
// the same (SrcColor: s_a). SrcAlphaSaturate is min(s_a, 1 - d_a) for colour and 1 for alpha.
enum class BlendFactor : uint8_t {
    Zero,
    One,
    SrcColor,
    OneMinusSrcColor,
    DstColor,
    OneMinusDstColor,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstAlpha,
    OneMinusDstAlpha,
    ConstantColor,
    OneMinusConstantColor,
    ConstantAlpha,
    OneMinusConstantAlpha,
    SrcAlphaSaturate,
};

// Blending as GL defines it for a floating-point colour buffer: nothing is clamped (not the
// source, the destination, the constant, nor the result), and every product and sum is one
// float operation rounded to nearest (no FMA: the same bits on every CPU and SIMD width), so
// 0 * inf is NaN as IEEE says. The framebuffer's colour is premultiplied, the convention of
// OpenEXR, whose files smash writes: a shader outputs colour already multiplied by its alpha
// (coverage), and "over" is blend_func(One, OneMinusSrcAlpha) for colour and alpha alike.
// A shader with a 3-component colour output has alpha 1.
struct BlendState {
    bool enabled = false;
    BlendEquation color_equation = BlendEquation::Add, alpha_equation = BlendEquation::Add;
    BlendFactor src_color = BlendFactor::One, dst_color = BlendFactor::Zero;
    BlendFactor src_alpha = BlendFactor::One, dst_alpha = BlendFactor::Zero;
    float constant[4] = {0, 0, 0, 0};
};

// Names for errors and tools ("Add", "OneMinusSrcAlpha"); nullptr for a value out of range.
const char* to_string(BlendEquation e);
const char* to_string(BlendFactor f);

}  // namespace smash::pipeline
