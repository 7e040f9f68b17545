// The compositor: GL's blend equations and factors against a double-precision evaluation of the
// same equations (random pixels and special values), the colour mask, the scissor rectangle,
// submission order for any thread count, and bad values through the C++ and C APIs.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "pipeline/pipeline_helpers.hpp"

using namespace smash;
using namespace smash::test;
using pipeline::BlendEquation;
using pipeline::BlendFactor;

namespace {

// Vertex shader: an RGBA colour and a clip-space position, passed through.
SmShader color_vertex_shader() {
    static SmShader s = [] {
        // clang-format off
        SmShader v = SmBeginShader(0, "pass_rgba_pos4"); {
            SmInputColor4f c;
            SmInputPoint4f p;
            SmOutputColor4f co;
            SmOutputPoint4f po;
            co = c;
            po = p;
        } SmEndShader();
        // clang-format on
        return v;
    }();
    return s;
}

// Fragment shader: the interpolated colour; depth and position passed through.
SmShader color_fragment_shader() {
    static SmShader s = [] {
        // clang-format off
        SmShader f = SmBeginShader(1, "rgba"); {
            SmInputColor4f c;
            SmInputParam1f z;
            SmInputParam2us xy;
            SmOutputColor4f o;
            SmOutputParam1f oz;
            SmOutputParam2us oxy;
            o = c;
            oz = z;
            oxy = xy;
        } SmEndShader();
        // clang-format on
        return f;
    }();
    return s;
}

// Fragment shader: the colour of an attribute (any float, inf and NaN included, reaches the
// compositor unchanged).
SmAttributeColor4f& tint() {
    static SmAttributeColor4f t("compositor_test_tint");
    return t;
}
SmShader tint_fragment_shader() {
    static SmShader s = [] {
        // clang-format off
        SmShader f = SmBeginShader(1, "tint"); {
            SmInputColor4f c;
            SmInputParam1f z;
            SmInputParam2us xy;
            SmOutputColor4f o;
            SmOutputParam1f oz;
            SmOutputParam2us oxy;
            o = tint();
            oz = z;
            oxy = xy;
        } SmEndShader();
        // clang-format on
        return f;
    }();
    return s;
}

struct CV {
    float rgba[4];
    float x, y, z, w;
};

void draw(pipeline::Context& ctx, const std::vector<CV>& verts) {
    ctx.begin(pipeline::Primitive::Triangles);
    for (const CV& v : verts) {
        ctx.param(v.rgba, 4, ir::Semantic::Color, "smColor4fv");
        const float p[4] = {v.x, v.y, v.z, v.w};
        ctx.vertex(p, 4, "smVertex4fv");
    }
    ctx.end();
}

// The whole viewport as two triangles, with a colour per corner (0-3: lower left, lower right,
// upper right, upper left) at clip depth z.
std::vector<CV> screen(const std::array<std::array<float, 4>, 4>& c, float z = 0) {
    const auto at = [&](int k, float x, float y) { return CV{{c[k][0], c[k][1], c[k][2], c[k][3]}, x, y, z, 1}; };
    return {at(0, -1, -1), at(1, 1, -1), at(2, 1, 1), at(0, -1, -1), at(2, 1, 1), at(3, -1, 1)};
}

std::array<std::array<float, 4>, 4> random_corners(std::mt19937& rng) {
    std::uniform_real_distribution<float> colour(-2.0f, 3.0f);
    std::array<std::array<float, 4>, 4> c;
    for (auto& v : c)
        for (float& x : v) x = colour(rng);
    return c;
}

// GL's blend equations in double: the reference the float compositor is compared with.
double ref_min(double a, double b) {
    if (a != a) return b;
    if (b != b) return a;
    if (a == b) return std::signbit(a) ? a : b;
    return a < b ? a : b;
}
double ref_max(double a, double b) {
    if (a != a) return b;
    if (b != b) return a;
    if (a == b) return std::signbit(a) ? b : a;
    return a < b ? b : a;
}
double ref_factor(BlendFactor f, int ch, const double* s, const double* d, const double* k) {
    switch (f) {
    case BlendFactor::Zero: return 0;
    case BlendFactor::One: return 1;
    case BlendFactor::SrcColor: return s[ch];
    case BlendFactor::OneMinusSrcColor: return 1 - s[ch];
    case BlendFactor::DstColor: return d[ch];
    case BlendFactor::OneMinusDstColor: return 1 - d[ch];
    case BlendFactor::SrcAlpha: return s[3];
    case BlendFactor::OneMinusSrcAlpha: return 1 - s[3];
    case BlendFactor::DstAlpha: return d[3];
    case BlendFactor::OneMinusDstAlpha: return 1 - d[3];
    case BlendFactor::ConstantColor: return k[ch];
    case BlendFactor::OneMinusConstantColor: return 1 - k[ch];
    case BlendFactor::ConstantAlpha: return k[3];
    case BlendFactor::OneMinusConstantAlpha: return 1 - k[3];
    case BlendFactor::SrcAlphaSaturate: return ch == 3 ? 1 : ref_min(s[3], 1 - d[3]);
    }
    ADD_FAILURE() << "factor " << int(f);
    return 0;
}

struct Config {
    BlendEquation eq_color = BlendEquation::Add, eq_alpha = BlendEquation::Add;
    BlendFactor src_color = BlendFactor::One, dst_color = BlendFactor::Zero;
    BlendFactor src_alpha = BlendFactor::One, dst_alpha = BlendFactor::Zero;
    float constant[4] = {0, 0, 0, 0};
    std::string name() const {
        return std::string(to_string(eq_color)) + "/" + to_string(eq_alpha) + " " + to_string(src_color) + "," +
               to_string(dst_color) + " " + to_string(src_alpha) + "," + to_string(dst_alpha);
    }
    void apply(pipeline::Context& ctx) const {
        ctx.blend_equation(eq_color, eq_alpha);
        ctx.blend_func(src_color, dst_color, src_alpha, dst_alpha);
        ctx.blend_color(constant[0], constant[1], constant[2], constant[3]);
    }
};

// Checks each channel of a blended pixel against the double-precision equations: the float result
// may differ by its roundings (the factor's 1 - x, two products, a sum: within 4 ulp of the
// terms' magnitudes, or a denormal step); min and max pick an input exactly; NaN and infinities
// as IEEE.
bool expect_blended(const Config& cfg, const float* s, const float* d, const float* got, const char* what, int which) {
    double sd[4], dd[4], kd[4];
    for (int ch = 0; ch < 4; ++ch) sd[ch] = s[ch], dd[ch] = d[ch], kd[ch] = cfg.constant[ch];
    for (int ch = 0; ch < 4; ++ch) {
        const bool alpha = ch == 3;
        const BlendEquation e = alpha ? cfg.eq_alpha : cfg.eq_color;
        const double sf = ref_factor(alpha ? cfg.src_alpha : cfg.src_color, ch, sd, dd, kd);
        const double df = ref_factor(alpha ? cfg.dst_alpha : cfg.dst_color, ch, sd, dd, kd);
        double want = 0, scale = 0;
        switch (e) {
        case BlendEquation::Add: want = sd[ch] * sf + dd[ch] * df; break;
        case BlendEquation::Subtract: want = sd[ch] * sf - dd[ch] * df; break;
        case BlendEquation::ReverseSubtract: want = dd[ch] * df - sd[ch] * sf; break;
        case BlendEquation::Min: want = ref_min(sd[ch], dd[ch]); break;
        case BlendEquation::Max: want = ref_max(sd[ch], dd[ch]); break;
        }
        const bool exact = e == BlendEquation::Min || e == BlendEquation::Max;
        if (!exact) scale = std::fabs(sd[ch] * sf) + std::fabs(dd[ch] * df);
        bool ok;
        if (std::isnan(want)) ok = std::isnan(got[ch]);
        else if (std::isinf(want) || std::isinf(scale)) ok = double(got[ch]) == want;
        else if (exact) ok = std::bit_cast<uint32_t>(got[ch]) == std::bit_cast<uint32_t>(float(want));
        else ok = std::fabs(double(got[ch]) - want) <= 4 * 0x1p-24 * scale + 0x1p-148;
        if (!ok) {
            ADD_FAILURE() << cfg.name() << " channel " << ch << " " << what << " " << which << ": s " << s[ch] << " d "
                          << d[ch] << " got " << got[ch] << " want " << want;
            return false;  // the first wrong channel says enough
        }
    }
    return true;
}

constexpr BlendFactor all_factors[] = {BlendFactor::Zero,
                                       BlendFactor::One,
                                       BlendFactor::SrcColor,
                                       BlendFactor::OneMinusSrcColor,
                                       BlendFactor::DstColor,
                                       BlendFactor::OneMinusDstColor,
                                       BlendFactor::SrcAlpha,
                                       BlendFactor::OneMinusSrcAlpha,
                                       BlendFactor::DstAlpha,
                                       BlendFactor::OneMinusDstAlpha,
                                       BlendFactor::ConstantColor,
                                       BlendFactor::OneMinusConstantColor,
                                       BlendFactor::ConstantAlpha,
                                       BlendFactor::OneMinusConstantAlpha,
                                       BlendFactor::SrcAlphaSaturate};
constexpr BlendEquation all_equations[] = {BlendEquation::Add, BlendEquation::Subtract, BlendEquation::ReverseSubtract,
                                           BlendEquation::Min, BlendEquation::Max};

// Every factor pair under Add, every equation with several pairs, separate colour and alpha.
std::vector<Config> configs(std::mt19937& rng) {
    std::uniform_real_distribution<float> k(-1.5f, 2.5f);
    std::uniform_int_distribution<int> pick(0, 14);
    std::vector<Config> list;
    const auto with_constant = [&](Config c) {
        for (float& v : c.constant) v = k(rng);
        list.push_back(c);
    };
    for (BlendFactor s : all_factors)
        for (BlendFactor d : all_factors) with_constant({BlendEquation::Add, BlendEquation::Add, s, d, s, d});
    for (BlendEquation ec : all_equations)
        for (BlendEquation ea : all_equations)
            for (int i = 0; i < 3; ++i)
                with_constant({ec, ea, all_factors[pick(rng)], all_factors[pick(rng)], all_factors[pick(rng)],
                               all_factors[pick(rng)]});
    return list;
}

struct Compositor : ::testing::Test {
    void SetUp() override {
        SmBindShader(color_vertex_shader());
        SmBindShader(color_fragment_shader());
    }
};

}  // namespace

TEST_F(Compositor, BlendingMatchesTheDoublePrecisionEquationsOnRandomPixels) {
    constexpr int W = 32, H = 32;
    std::mt19937 rng(17);
    const auto dst_geometry = screen(random_corners(rng), 0.0f), src_geometry = screen(random_corners(rng), 0.0f);
    // Each draw's colours alone, pixel by pixel.
    const auto alone = [&](const std::vector<CV>& g) {
        auto ctx = make_context(W, H, 1, 16);
        draw(ctx, g);
        return copy_of(ctx.framebuffer().color());
    };
    const std::vector<float> dst = alone(dst_geometry), src = alone(src_geometry);
    auto ctx = make_context(W, H, 2, 16);
    for (const Config& cfg : configs(rng)) {
        ctx.blend(false);
        ctx.clear(true, true);
        draw(ctx, dst_geometry);
        ctx.blend(true);
        cfg.apply(ctx);
        draw(ctx, src_geometry);
        const auto& got = ctx.framebuffer().color();
        for (int p = 0; p < W * H; ++p)
            if (!expect_blended(cfg, &src[4 * p], &dst[4 * p], &got[4 * p], "pixel", p)) return;
    }
}

TEST_F(Compositor, BlendingSpecialValuesAsIeee) {
    SmBindShader(tint_fragment_shader());
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const float values[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 2.0f, inf, -inf, nan, 1e-40f, -0x1p-149f, 1e15f, -3e12f};
    constexpr int n = int(std::size(values));
    std::mt19937 rng(4);
    std::vector<Config> list = configs(rng);
    // Fewer of them: each takes a draw per (source, destination) pair.
    std::vector<Config> some;
    for (size_t i = 0; i < list.size(); i += 7) some.push_back(list[i]);
    auto ctx = make_context(4, 4, 1, 4);
    const auto quad = screen({});
    for (const Config& cfg : some)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                // Four different values per pixel, source and destination.
                const float s[4] = {values[i], values[(i + 3) % n], values[(i + 7) % n], values[(i + 1) % n]};
                const float d[4] = {values[j], values[(j + 5) % n], values[(j + 2) % n], values[(j + 9) % n]};
                tint() = glm::vec4(s[0], s[1], s[2], s[3]);
                ctx.blend(true);
                cfg.apply(ctx);
                ctx.clear_color(d[0], d[1], d[2], d[3]);
                ctx.clear(true, true);
                draw(ctx, quad);  // into a tile just cleared: its buffer, filled with the clear colour
                if (!expect_blended(cfg, s, d, ctx.framebuffer().color(1, 2), "values", i * n + j)) return;
            }
}

TEST_F(Compositor, BlendStateIgnoredWhileBlendingIsOff) {
    std::mt19937 rng(5);
    const auto a = screen(random_corners(rng), 0.2f), b = screen(random_corners(rng), -0.3f);
    const auto frame = [&](bool set_state) {
        auto ctx = make_context(40, 24, 2, 8);
        ctx.depth_test(true);
        if (set_state) {
            ctx.blend_equation(BlendEquation::ReverseSubtract, BlendEquation::Max);
            ctx.blend_func(BlendFactor::DstColor, BlendFactor::SrcAlphaSaturate);
            ctx.blend_color(1, 2, 3, 4);
            ctx.blend(true);
            ctx.blend(false);
        }
        draw(ctx, a);
        draw(ctx, b);
        return copy_of(ctx.framebuffer().color());
    };
    EXPECT_TRUE(same_bits(frame(false), frame(true)));
}

TEST_F(Compositor, OneZeroBlendingGivesTheUnblendedFrame) {
    // s * 1 + d * 0 is s for finite pixels (not -0: the corners are drawn from [-2, 3]).
    std::mt19937 rng(6);
    const auto a = screen(random_corners(rng), 0.2f), b = screen(random_corners(rng), -0.3f);
    const auto frame = [&](bool blend) {
        auto ctx = make_context(40, 24, 2, 8);
        ctx.depth_test(true);
        ctx.blend(blend);
        draw(ctx, a);
        draw(ctx, b);
        return copy_of(ctx.framebuffer().color());
    };
    EXPECT_TRUE(same_bits(frame(false), frame(true)));
}

// Many overlapping triangles of one draw blended "over" (premultiplied): the result is the
// sequential composite in submission order, bit for bit the same for 1, 2 and 3 threads and any
// tile size, with and without the early depth test's overdraw skipping (which blending must turn
// off: an earlier fragment under a later one still shows).
TEST_F(Compositor, OverBlendsInSubmissionOrderForAnyThreadCount) {
    constexpr int W = 48, H = 40;
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> pos(-1.3f, 1.3f), unit(0.0f, 1.0f);
    std::vector<CV> tris;
    for (int t = 0; t < 40; ++t) {
        const float a = 0.2f + 0.7f * unit(rng);
        const float c[4] = {a * unit(rng), a * unit(rng), a * unit(rng), a};  // premultiplied
        for (int k = 0; k < 3; ++k) tris.push_back({{c[0], c[1], c[2], c[3]}, pos(rng), pos(rng), 0.1f, 1});
    }
    const auto render = [&](int threads, int tile, bool skip, const std::vector<CV>& what) {
        auto ctx = make_context(W, H, threads, tile, skip);
        ctx.depth_test(true);
        ctx.depth_func(pipeline::DepthFunc::LEqual);
        ctx.clear_color(0.1f, 0.2f, 0.3f, 1.0f);
        ctx.clear(true, true);
        ctx.blend(true);
        ctx.blend_func(BlendFactor::One, BlendFactor::OneMinusSrcAlpha);
        draw(ctx, what);
        return copy_of(ctx.framebuffer().color());
    };
    const std::vector<float> one = render(1, 16, true, tris);
    for (int threads : {2, 3})
        for (int tile : {8, 16, 64})
            for (bool skip : {false, true})
                EXPECT_TRUE(same_bits(one, render(threads, tile, skip, tris))) << threads << " threads, tile " << tile;
    // The reference: each triangle's coverage on its own (blending off), then "over" in order, in double.
    std::vector<double> ref(4 * W * H);
    for (int p = 0; p < W * H; ++p) ref[4 * p] = 0.1, ref[4 * p + 1] = 0.2, ref[4 * p + 2] = 0.3, ref[4 * p + 3] = 1;
    SmBindShader(color_fragment_shader());
    for (size_t t = 0; t < tris.size(); t += 3) {
        auto ctx = make_context(W, H, 1, 16);
        draw(ctx, {tris[t], tris[t + 1], tris[t + 2]});
        const auto& cov = ctx.framebuffer().color();
        const float* c = tris[t].rgba;
        for (int p = 0; p < W * H; ++p)
            if (cov[4 * p + 3] != 0)
                for (int ch = 0; ch < 4; ++ch) ref[4 * p + ch] = c[ch] + ref[4 * p + ch] * (1 - double(c[3]));
    }
    size_t differ = 0;
    for (size_t i = 0; i < ref.size(); ++i) differ += std::fabs(one[i] - ref[i]) > 1e-5;
    EXPECT_EQ(differ, 0u);
    // Order matters: the same triangles reversed give another picture.
    std::vector<CV> reversed(tris.rbegin(), tris.rend());
    const auto back = render(1, 16, true, reversed);
    size_t changed = 0;
    for (size_t i = 0; i < back.size(); ++i) changed += std::fabs(back[i] - one[i]) > 1e-3;
    EXPECT_GT(changed, 100u);
}

TEST_F(Compositor, ColorMaskWritesOnlyItsChannelsInDrawsAndClears) {
    auto ctx = make_context(16, 16, 2, 8);
    ctx.clear_color(0.25f, 0.5f, 0.75f, 1.0f);
    ctx.clear(true, true);
    ctx.color_mask(true, false, true, false);
    const auto quad = screen({{{2, 3, 4, 5}, {2, 3, 4, 5}, {2, 3, 4, 5}, {2, 3, 4, 5}}});
    draw(ctx, quad);
    const float* p = ctx.framebuffer().color(5, 9);
    EXPECT_EQ(p[0], 2.0f);
    EXPECT_EQ(p[1], 0.5f);
    EXPECT_EQ(p[2], 4.0f);
    EXPECT_EQ(p[3], 1.0f);
    // Blended, then masked: green and alpha keep the pixel's.
    ctx.blend(true);
    ctx.blend_func(BlendFactor::One, BlendFactor::One);
    draw(ctx, quad);
    p = ctx.framebuffer().color(5, 9);
    EXPECT_EQ(p[0], 4.0f);
    EXPECT_EQ(p[1], 0.5f);
    EXPECT_EQ(p[2], 8.0f);
    EXPECT_EQ(p[3], 1.0f);
    // A clear with the mask clears the masked channels only.
    ctx.clear_color(0, 0, 0, 0);
    ctx.color_mask(false, true, false, true);
    ctx.clear(true, false);
    p = ctx.framebuffer().color(15, 15);
    EXPECT_EQ(p[0], 4.0f);
    EXPECT_EQ(p[1], 0.0f);
    EXPECT_EQ(p[2], 8.0f);
    EXPECT_EQ(p[3], 0.0f);
    ctx.color_mask(false, false, false, false);
    ctx.blend(false);
    draw(ctx, quad);
    EXPECT_EQ(ctx.framebuffer().color(3, 3)[0], 4.0f);
}

TEST_F(Compositor, ScissorLimitsDrawsAndClears) {
    constexpr int W = 40, H = 30;
    auto ctx = make_context(W, H, 2, 8);
    ctx.clear_color(0.5f, 0.5f, 0.5f, 0.5f);
    ctx.clear(true, true);
    ctx.scissor(-5, 7, 20, 100);  // x 0..14, y 7..29: reaches past the framebuffer
    ctx.scissor_test(true);
    ctx.reset_stats();
    const auto quad = screen({{{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}}});
    draw(ctx, quad);
    const auto inside = [](int x, int y) { return x <= 14 && y >= 7; };
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            ASSERT_EQ(ctx.framebuffer().color(x, y)[0], inside(x, y) ? 1.0f : 0.5f) << x << "," << y;
    EXPECT_EQ(ctx.stats().fragments_written, size_t(15 * 23));
    EXPECT_EQ(ctx.stats().tiles_visited, size_t(2 * 4));  // tiles meeting x 0..14, y 7..29
    // A clear with the scissor test on clears the rectangle only.
    ctx.scissor(10, 0, 5, 3);
    ctx.clear_color(0, 0, 0, 0);
    ctx.clear(true, true);
    EXPECT_EQ(ctx.framebuffer().color(12, 1)[0], 0.0f);
    EXPECT_EQ(*ctx.framebuffer().depth(12, 1), 1.0f);
    EXPECT_EQ(ctx.framebuffer().color(12, 3)[0], 0.5f);
    EXPECT_EQ(ctx.framebuffer().color(9, 1)[0], 0.5f);
    // An empty rectangle draws nothing; the test off draws everywhere again.
    ctx.scissor(3, 3, 0, 10);
    ctx.reset_stats();
    draw(ctx, screen({{{2, 2, 2, 2}, {2, 2, 2, 2}, {2, 2, 2, 2}, {2, 2, 2, 2}}}));
    EXPECT_EQ(ctx.stats().fragments_written, 0u);
    ctx.scissor_test(false);
    draw(ctx, screen({{{2, 2, 2, 2}, {2, 2, 2, 2}, {2, 2, 2, 2}, {2, 2, 2, 2}}}));
    EXPECT_EQ(ctx.stats().fragments_written, size_t(W * H));
}

TEST_F(Compositor, BadValuesAreErrorsAndChangeNothing) {
    auto ctx = make_context(8, 8);
    ctx.blend_func(BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha);
    EXPECT_THROW(ctx.blend_func(BlendFactor(15), BlendFactor::One), Error);
    EXPECT_THROW(ctx.blend_func(BlendFactor::One, BlendFactor::One, BlendFactor::One, BlendFactor(200)), Error);
    EXPECT_THROW(ctx.blend_equation(BlendEquation(5)), Error);
    EXPECT_EQ(ctx.blend_state().src_color, BlendFactor::SrcAlpha);
    EXPECT_EQ(ctx.blend_state().dst_alpha, BlendFactor::OneMinusSrcAlpha);
    EXPECT_EQ(ctx.blend_state().color_equation, BlendEquation::Add);
    EXPECT_THROW(ctx.scissor(0, 0, -1, 4), Error);
    EXPECT_THROW(ctx.scissor(0, 0, 4, (1 << 30) + 1), Error);
    EXPECT_THROW(ctx.scissor(-(1 << 30) - 1, 0, 4, 4), Error);
    try {
        ctx.blend_equation(BlendEquation::Min, BlendEquation(9));
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("9 is not a BlendEquation"), std::string::npos) << e.what();
    }
}

// The alpha test keeps exactly the fragments with alpha >= ref: a frame drawn without it gives
// each pixel's fragment (and its alpha); with it, a pixel shows that fragment where its alpha is
// >= ref and otherwise what was there, in colour and depth (a discarded fragment writes no
// depth, so a draw behind it shows through). Every thread count and tile size, the same bits.
TEST_F(Compositor, AlphaTestDiscardsBelowRefBeforeTheDepthTest) {
    constexpr int W = 40, H = 36;
    // Alpha runs from -0.2 on the left to 1.3 on the right, colours vary too; in front (clip z 0).
    const std::vector<CV> front = screen(
        {{{0.9f, 0.1f, 0.2f, -0.2f}, {0.1f, 0.8f, 0.3f, 1.3f}, {0.2f, 0.3f, 0.9f, 1.3f}, {0.7f, 0.6f, 0.1f, -0.2f}}},
        0.0f);
    const std::vector<CV> behind =
        screen({{{0.3f, 0.3f, 0.3f, 1}, {0.3f, 0.3f, 0.3f, 1}, {0.3f, 0.3f, 0.3f, 1}, {0.3f, 0.3f, 0.3f, 1}}}, 0.5f);
    const auto render = [&](int threads, int tile, bool test, bool second, std::vector<float>* depth = nullptr) {
        auto ctx = make_context(W, H, threads, tile);
        ctx.depth_test(true);
        ctx.clear_color(0.1f, 0.2f, 0.3f, 0.25f);
        ctx.clear(true, true);
        ctx.alpha_test(test);
        ctx.alpha_ref(0.5f);
        draw(ctx, front);
        ctx.alpha_test(false);
        if (second) draw(ctx, behind);
        if (depth) {
            depth->resize(size_t(W) * H);
            ctx.read_depth(depth->data());
        }
        return copy_of(ctx.framebuffer().color());
    };
    const std::vector<float> all = render(1, 16, false, false);
    std::vector<float> depth;
    const std::vector<float> kept = render(1, 16, true, false, &depth);
    size_t n_kept = 0, n_dropped = 0;
    for (int p = 0; p < W * H; ++p) {
        const float a = all[4 * size_t(p) + 3];
        const bool keep = a >= 0.5f;
        (keep ? n_kept : n_dropped) += 1;
        const float clear[4] = {0.1f, 0.2f, 0.3f, 0.25f};
        for (int ch = 0; ch < 4; ++ch)
            ASSERT_EQ(kept[4 * size_t(p) + ch], keep ? all[4 * size_t(p) + ch] : clear[ch])
                << "pixel " << p << " alpha " << a;
        ASSERT_EQ(depth[size_t(p)], keep ? 0.5f : 1.0f) << "pixel " << p;
    }
    EXPECT_GT(n_kept, size_t(W * H / 4));
    EXPECT_GT(n_dropped, size_t(W * H / 4));
    // The grey quad behind shows where the front one was discarded (no depth written there).
    const std::vector<float> both = render(1, 16, true, true);
    for (int p = 0; p < W * H; ++p) {
        const bool keep = all[4 * size_t(p) + 3] >= 0.5f;
        ASSERT_EQ(both[4 * size_t(p)], keep ? all[4 * size_t(p)] : 0.3f) << "pixel " << p;
    }
    for (int threads : {2, 3})
        for (int tile : {8, 16, 64})
            EXPECT_TRUE(same_bits(both, render(threads, tile, true, true))) << threads << " threads, tile " << tile;
    // Blending on: the kept fragments blend, the discarded ones leave the pixel alone.
    {
        auto ctx = make_context(W, H, 2, 16);
        ctx.clear_color(0.1f, 0.2f, 0.3f, 0.25f);
        ctx.clear(true, true);
        ctx.blend(true);
        ctx.blend_func(BlendFactor::One, BlendFactor::One);
        ctx.alpha_test(true);
        draw(ctx, front);
        const std::vector<float> added = copy_of(ctx.framebuffer().color());
        for (int p = 0; p < W * H; ++p) {
            const bool keep = all[4 * size_t(p) + 3] >= 0.5f;
            ASSERT_EQ(added[4 * size_t(p)], keep ? all[4 * size_t(p)] + 0.1f : 0.1f) << "pixel " << p;
        }
    }
    // NaN alpha is discarded, infinite alpha kept, whatever the reference.
    SmBindShader(tint_fragment_shader());
    for (float a : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        tint() = glm::vec4(0.5f, 0.5f, 0.5f, a);
        auto ctx = make_context(8, 8, 1, 8);
        ctx.alpha_test(true);
        ctx.alpha_ref(-1.0f);
        draw(ctx, screen({{{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}}}));
        const std::vector<float> px = copy_of(ctx.framebuffer().color());
        EXPECT_EQ(px[0], std::isnan(a) ? 0.0f : 0.5f) << a;
    }
    auto ctx = make_context(8, 8);
    EXPECT_THROW(ctx.alpha_ref(std::numeric_limits<float>::quiet_NaN()), Error);
}

// The C API's GL values reach the same state: each equation and factor drawn through sm* calls
// and through the Context gives the same bits; unknown values are SM_INVALID_ENUM.
TEST_F(Compositor, CApiMapsGlValuesAndRefusesOthers) {
    const std::pair<unsigned, BlendFactor> factors[] = {
        {SM_ZERO, BlendFactor::Zero},
        {SM_ONE, BlendFactor::One},
        {SM_SRC_COLOR, BlendFactor::SrcColor},
        {SM_ONE_MINUS_SRC_COLOR, BlendFactor::OneMinusSrcColor},
        {SM_DST_COLOR, BlendFactor::DstColor},
        {SM_ONE_MINUS_DST_COLOR, BlendFactor::OneMinusDstColor},
        {SM_SRC_ALPHA, BlendFactor::SrcAlpha},
        {SM_ONE_MINUS_SRC_ALPHA, BlendFactor::OneMinusSrcAlpha},
        {SM_DST_ALPHA, BlendFactor::DstAlpha},
        {SM_ONE_MINUS_DST_ALPHA, BlendFactor::OneMinusDstAlpha},
        {SM_CONSTANT_COLOR, BlendFactor::ConstantColor},
        {SM_ONE_MINUS_CONSTANT_COLOR, BlendFactor::OneMinusConstantColor},
        {SM_CONSTANT_ALPHA, BlendFactor::ConstantAlpha},
        {SM_ONE_MINUS_CONSTANT_ALPHA, BlendFactor::OneMinusConstantAlpha},
        {SM_SRC_ALPHA_SATURATE, BlendFactor::SrcAlphaSaturate}};
    const std::pair<unsigned, BlendEquation> equations[] = {{SM_FUNC_ADD, BlendEquation::Add},
                                                            {SM_FUNC_SUBTRACT, BlendEquation::Subtract},
                                                            {SM_FUNC_REVERSE_SUBTRACT, BlendEquation::ReverseSubtract},
                                                            {SM_MIN, BlendEquation::Min},
                                                            {SM_MAX, BlendEquation::Max}};
    std::mt19937 rng(21);
    const auto dst = screen(random_corners(rng)), src = screen(random_corners(rng));
    SmContext* c = nullptr;
    ASSERT_EQ(smCreateContext(16, 16, 1, 0, &c), SM_OK);
    ASSERT_EQ(smMakeCurrent(c), SM_OK);
    auto ctx = make_context(16, 16);
    const auto sm_draw = [](const std::vector<CV>& g) {
        ASSERT_EQ(smBegin(SM_TRIANGLES), SM_OK);
        for (const CV& v : g) {
            ASSERT_EQ(smColor4fv(v.rgba), SM_OK);
            ASSERT_EQ(smVertex4f(v.x, v.y, v.z, v.w), SM_OK);
        }
        ASSERT_EQ(smEnd(), SM_OK);
    };
    std::vector<float> got(16 * 16 * 4);
    for (size_t i = 0; i < std::size(factors); ++i) {
        const auto [sc, s] = factors[i];
        const auto [dc, d] = factors[(i * 7 + 3) % std::size(factors)];
        const auto [ec, e] = equations[i % std::size(equations)];
        const auto [eac, ea] = equations[(i + 2) % std::size(equations)];
        ASSERT_EQ(smDisable(SM_BLEND), SM_OK);
        ASSERT_EQ(smClear(SM_COLOR_BUFFER_BIT | SM_DEPTH_BUFFER_BIT), SM_OK);
        sm_draw(dst);
        ASSERT_EQ(smEnable(SM_BLEND), SM_OK);
        ASSERT_EQ(smBlendFuncSeparate(sc, dc, dc, sc), SM_OK);
        ASSERT_EQ(smBlendEquationSeparate(ec, eac), SM_OK);
        ASSERT_EQ(smBlendColor(0.5f, -1.0f, 2.0f, 0.25f), SM_OK);
        sm_draw(src);
        ASSERT_EQ(smReadColor(got.data()), SM_OK);

        ctx.blend(false);
        ctx.clear(true, true);
        draw(ctx, dst);
        ctx.blend(true);
        ctx.blend_func(s, d, d, s);
        ctx.blend_equation(e, ea);
        ctx.blend_color(0.5f, -1.0f, 2.0f, 0.25f);
        draw(ctx, src);
        EXPECT_TRUE(same_bits(got, ctx.framebuffer().color())) << to_string(s) << " " << to_string(d);
    }
    // smColorMask and smScissor reach the context too.
    ASSERT_EQ(smDisable(SM_BLEND), SM_OK);
    ASSERT_EQ(smColorMask(1, 0, 0, 0), SM_OK);
    ASSERT_EQ(smScissor(0, 0, 4, 4), SM_OK);
    ASSERT_EQ(smEnable(SM_SCISSOR_TEST), SM_OK);
    sm_draw(screen({{{7, 7, 7, 7}, {7, 7, 7, 7}, {7, 7, 7, 7}, {7, 7, 7, 7}}}));
    ASSERT_EQ(smReadColor(got.data()), SM_OK);
    EXPECT_EQ(got[0], 7.0f);
    EXPECT_NE(got[1], 7.0f);
    EXPECT_NE(got[4 * (5 * 16 + 5)], 7.0f);

    EXPECT_EQ(smBlendFunc(0x0309, SM_ONE), SM_INVALID_ENUM);
    EXPECT_NE(std::string(smGetErrorString()).find("777 is not a blend factor"), std::string::npos)
        << smGetErrorString();
    EXPECT_EQ(smBlendFuncSeparate(SM_ONE, SM_ONE, SM_ONE, 2), SM_INVALID_ENUM);
    EXPECT_NE(std::string(smGetErrorString()).find("2 is not a blend factor"), std::string::npos) << smGetErrorString();
    EXPECT_EQ(smBlendEquation(0x8009), SM_INVALID_ENUM);
    EXPECT_EQ(smBlendEquationSeparate(SM_FUNC_ADD, 0), SM_INVALID_ENUM);
    EXPECT_EQ(smScissor(0, 0, 4, -4), SM_INVALID_VALUE);
    EXPECT_NE(std::string(smGetErrorString()).find("scissor(0, 0, 4, -4)"), std::string::npos) << smGetErrorString();
    // smAlphaFunc and SM_ALPHA_TEST: the same bits as Context::alpha_test and alpha_ref.
    ASSERT_EQ(smScissor(0, 0, 16, 16), SM_OK);
    ASSERT_EQ(smColorMask(1, 1, 1, 1), SM_OK);
    const auto ramp = screen({{{1, 0, 0, -0.2f}, {0, 1, 0, 1.3f}, {0, 0, 1, 1.3f}, {1, 1, 0, -0.2f}}});
    ASSERT_EQ(smClear(SM_COLOR_BUFFER_BIT | SM_DEPTH_BUFFER_BIT), SM_OK);
    ASSERT_EQ(smAlphaFunc(SM_GEQUAL, 0.6f), SM_OK);
    ASSERT_EQ(smEnable(SM_ALPHA_TEST), SM_OK);
    sm_draw(ramp);
    ASSERT_EQ(smDisable(SM_ALPHA_TEST), SM_OK);
    ASSERT_EQ(smReadColor(got.data()), SM_OK);
    ctx.blend(false);
    ctx.clear(true, true);
    ctx.alpha_ref(0.6f);
    ctx.alpha_test(true);
    draw(ctx, ramp);
    ctx.alpha_test(false);
    EXPECT_TRUE(same_bits(got, ctx.framebuffer().color()));
    size_t discarded = 0;
    for (size_t p = 0; p < 16 * 16; ++p) discarded += got[4 * p + 3] == 0.0f;
    EXPECT_GT(discarded, 16u) << "the left of the ramp, alpha below 0.6, is discarded";
    EXPECT_EQ(smAlphaFunc(SM_LESS, 0.5f), SM_INVALID_ENUM);
    EXPECT_NE(std::string(smGetErrorString()).find("use SM_GEQUAL"), std::string::npos) << smGetErrorString();
    EXPECT_EQ(smAlphaFunc(SM_GEQUAL, NAN), SM_INVALID_VALUE);
    smMakeCurrent(nullptr);
    EXPECT_EQ(smBlendFunc(SM_ONE, SM_ONE), SM_INVALID_OPERATION);
    smDestroyContext(c);
}
