// Shaders and small drawing helpers shared by the pipeline tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include <smash/pipeline/pipeline.hpp>
#include <smash/smash.hpp>

namespace smash::test {

// Vertex shader: a texture coordinate and a clip-space position, passed through.
inline SmShader pass_vertex_shader() {
    static SmShader s = [] {
        // clang-format off
        SmShader v = SmBeginShader(0, "pass_uv_pos4"); {
            SmInputTexCoord2f t;
            SmInputPoint4f p;
            SmOutputTexCoord2f to;
            SmOutputPoint4f po;
            to = t;
            po = p;
        } SmEndShader();
        // clang-format on
        return v;
    }();
    return s;
}

// Fragment shader: colour (u, v, 8x8 checker of uv, 1); depth and position passed through.
inline SmShader uv_fragment_shader() {
    static SmShader s = [] {
        // clang-format off
        SmShader f = SmBeginShader(1, "uv_checker"); {
            SmInputTexCoord2f t;
            SmInputParam1f z;
            SmInputParam2us xy;
            SmOutputColor4f c;
            SmOutputParam1f oz;
            SmOutputParam2us oxy;
            SmRegParam1f checker = frac((floor(t.x() * 8) + floor(t.y() * 8)) * 0.5) * 2;
            c = SmColor4f(t.x(), t.y(), checker, 1);
            oz = z;
            oxy = xy;
        } SmEndShader();
        // clang-format on
        return f;
    }();
    return s;
}

// Fragment shader that moves depth (so the depth test must wait until after shading).
inline SmShader depth_bias_fragment_shader() {
    static SmShader s = [] {
        // clang-format off
        SmShader f = SmBeginShader(1, "uv_depth_bias"); {
            SmInputTexCoord2f t;
            SmInputParam1f z;
            SmInputParam2us xy;
            SmOutputColor4f c;
            SmOutputParam1f oz;
            SmOutputParam2us oxy;
            c = SmColor4f(t.x(), t.y(), 0, 1);
            oz = z * 0.5;
            oxy = xy;
        } SmEndShader();
        // clang-format on
        return f;
    }();
    return s;
}

struct V {
    float u, v;        // texture coordinate
    float x, y, z, w;  // clip-space position
};

// Clip coordinates (w = 1) of window position (wx, wy) for a viewport (vx, vy, vw, vh).
inline V at_window(double wx, double wy, double z = 0, float u = 0, float v = 0, int vx = 0, int vy = 0, int vw = 64,
                   int vh = 64) {
    return {u, v, float((wx - vx) / (vw * 0.5) - 1.0), float((wy - vy) / (vh * 0.5) - 1.0), float(z), 1.0f};
}

// Draws triangles through immediate mode (smBegin/smTexCoord2fv/smVertex4fv/smEnd equivalents).
inline void draw(pipeline::Context& ctx, const std::vector<V>& verts,
                 pipeline::Primitive mode = pipeline::Primitive::Triangles) {
    ctx.begin(mode);
    for (const V& v : verts) {
        const float t[2] = {v.u, v.v}, p[4] = {v.x, v.y, v.z, v.w};
        ctx.param(t, 2, ir::Semantic::TexCoord, "smTexCoord2fv");
        ctx.vertex(p, 4, "smVertex4fv");
    }
    ctx.end();
}

inline pipeline::Context make_context(int w, int h, int threads = 1, int tile = 64, bool skip = true) {
    pipeline::ContextOptions o;
    o.width = w, o.height = h, o.threads = threads, o.tile_size = tile;
    o.skip_overdraw = o.skip_hidden = skip;  // skipped work, or every fragment shaded
    return pipeline::Context(o);
}

inline bool same_bits(std::span<const float> a, std::span<const float> b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// A copy of a framebuffer's colour or depth (Framebuffer::color() is a view of its memory).
inline std::vector<float> copy_of(std::span<const float> pixels) { return {pixels.begin(), pixels.end()}; }

// Alpha > 0 per pixel, row 0 at the bottom.
inline std::vector<uint8_t> coverage(pipeline::Context& ctx) {
    const auto& c = ctx.framebuffer().color();
    std::vector<uint8_t> m(c.size() / 4);
    for (size_t i = 0; i < m.size(); ++i) m[i] = c[4 * i + 3] > 0;
    return m;
}

}  // namespace smash::test
