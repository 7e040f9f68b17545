// Internal: the compositor's state, the shaded batch it takes from the fragment kernel, and its
// per-pixel arithmetic (blending, the colour mask). The stage itself, which takes a shaded batch
// in lane order through the late depth test and into the tile, is compositor_stage.hpp, compiled
// with the rasterizer once per instruction set.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "smash/pipeline/blend.hpp"

namespace smash::pipeline::detail {

// What the compositor does besides the depth test, as the context sets it (Context::blend,
// color_mask, scissor, alpha_test).
struct CompositeState {
    BlendState blend;
    // The alpha test: a fragment whose alpha is not >= alpha_ref (below it, or NaN) is discarded
    // before the depth test, writing neither depth nor colour. On, it moves the depth test after
    // shading (a discarded fragment must not have written depth).
    bool alpha_test = false;
    float alpha_ref = 0.5f;
    uint8_t mask = 15;  // bit k: channel k (R, G, B, A) is written
    bool scissor = false;
    int scissor_rect[4] = {0, 0, 0, 0};  // x, y, width, height (width, height >= 0)
    // Every channel replaced by the fragment's: the rasterizer's fast path (8 lanes stored whole).
    bool replaces() const { return !blend.enabled && mask == 15 && !alpha_test; }
};

// The boundary between shading and compositing: a batch the fragment kernel shaded, n lanes, live
// where mask bits are set, at positions pos (x | y << 16), or at moved (the shader's position
// output, as bits) when not null; depth z (the shader's or the rasterizer's); colour rgba (alpha
// null: 1).
struct ShadedBatch {
    size_t n;
    const uint32_t* mask;
    const uint32_t* pos;
    const float* moved;
    const float* z;
    const float* rgba[4];
    // Multisampled: each lane's samples (bit k: sample k), and its depth at each sample (samples
    // per lane) where the depth is tested here and the shader did not write it.
    const uint32_t* smask = nullptr;
    const float* sz = nullptr;
};

// IEEE minimumNumber / maximumNumber, the shader ops' rule: a NaN operand loses, -0 < +0.
inline float blend_min(float a, float b) {
    if (a != a) return b;
    if (b != b) return a;
    if (a == b) return std::signbit(a) ? a : b;
    return a < b ? a : b;
}
inline float blend_max(float a, float b) {
    if (a != a) return b;
    if (b != b) return a;
    if (a == b) return std::signbit(a) ? b : a;
    return a < b ? b : a;
}

// Factor f for channel ch (0-2 colour, 3 alpha) of source s, destination d, constant k.
inline float blend_factor(BlendFactor f, int ch, const float* s, const float* d, const float* k) {
    switch (f) {
    case BlendFactor::Zero: return 0.0f;
    case BlendFactor::One: return 1.0f;
    case BlendFactor::SrcColor: return s[ch];
    case BlendFactor::OneMinusSrcColor: return 1.0f - s[ch];
    case BlendFactor::DstColor: return d[ch];
    case BlendFactor::OneMinusDstColor: return 1.0f - d[ch];
    case BlendFactor::SrcAlpha: return s[3];
    case BlendFactor::OneMinusSrcAlpha: return 1.0f - s[3];
    case BlendFactor::DstAlpha: return d[3];
    case BlendFactor::OneMinusDstAlpha: return 1.0f - d[3];
    case BlendFactor::ConstantColor: return k[ch];
    case BlendFactor::OneMinusConstantColor: return 1.0f - k[ch];
    case BlendFactor::ConstantAlpha: return k[3];
    case BlendFactor::OneMinusConstantAlpha: return 1.0f - k[3];
    case BlendFactor::SrcAlphaSaturate: return ch == 3 ? 1.0f : blend_min(s[3], 1.0f - d[3]);
    }
    return 0.0f;  // unreachable: Context refuses other values
}

inline float blend_channel(BlendEquation e, float s, float sf, float d, float df) {
    switch (e) {
    case BlendEquation::Add: return s * sf + d * df;
    case BlendEquation::Subtract: return s * sf - d * df;
    case BlendEquation::ReverseSubtract: return d * df - s * sf;
    case BlendEquation::Min: return blend_min(s, d);
    case BlendEquation::Max: return blend_max(s, d);
    }
    return d;  // unreachable
}

// Fragment colour s into pixel d (RGBA, in place): blended when blending is on, then the
// channels of the mask written. Factors are taken from the pixel before it changes.
inline void composite_pixel(const CompositeState& st, const float* s, float* d) {
    float out[4];
    if (st.blend.enabled) {
        const BlendState& b = st.blend;
        for (int ch = 0; ch < 4; ++ch) {
            const bool alpha = ch == 3;
            const float sf = blend_factor(alpha ? b.src_alpha : b.src_color, ch, s, d, b.constant);
            const float df = blend_factor(alpha ? b.dst_alpha : b.dst_color, ch, s, d, b.constant);
            out[ch] = blend_channel(alpha ? b.alpha_equation : b.color_equation, s[ch], sf, d[ch], df);
        }
    } else {
        for (int ch = 0; ch < 4; ++ch) out[ch] = s[ch];
    }
    for (int ch = 0; ch < 4; ++ch)
        if (st.mask >> ch & 1) d[ch] = out[ch];
}

}  // namespace smash::pipeline::detail
