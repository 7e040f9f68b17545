// Packets and units: headers, programs loading by depth counter, pass-through of unknown
// packets, broadcast to parallel copies, unit capabilities, chained vertex units, and attribute
// values loaded at each draw.
#include <gtest/gtest.h>

#include <numeric>

#include "pipeline/pipeline_helpers.hpp"
#include "sphere_scene.hpp"

using namespace smash;
using namespace smash::pipeline;
using namespace smash::test;

namespace {

// A chain v0 -> v1 -> rasterizer -> 3 parallel fragment units -> compositor.
struct TestChain {
    ProgramTable programs;
    Chain chain;
    std::vector<ShadingUnit*> frag;
    ShadingUnit *v0 = nullptr, *v1 = nullptr;
    ForwardingUnit* raster = nullptr;
    explicit TestChain(UnitCaps caps = {}) {
        auto add_one = [&](std::unique_ptr<Unit> u) {
            Unit* p = u.get();
            std::vector<std::unique_ptr<Unit>> s;
            s.push_back(std::move(u));
            chain.add_stage(std::move(s));
            return p;
        };
        v0 = static_cast<ShadingUnit*>(add_one(std::make_unique<ShadingUnit>("v0", caps, &programs)));
        v1 = static_cast<ShadingUnit*>(add_one(std::make_unique<ShadingUnit>("v1", caps, &programs)));
        raster = static_cast<ForwardingUnit*>(add_one(std::make_unique<ForwardingUnit>("rasterizer")));
        std::vector<std::unique_ptr<Unit>> copies;
        for (int i = 0; i < 3; ++i) {
            copies.push_back(std::make_unique<ShadingUnit>("fragment copy " + std::to_string(i), caps, &programs));
            frag.push_back(static_cast<ShadingUnit*>(copies.back().get()));
        }
        chain.add_stage(std::move(copies));
        add_one(std::make_unique<ForwardingUnit>("compositor"));
    }
};

}  // namespace

TEST(Packets, HeaderHoldsTypeLengthDepthAndBroadcastInOneWord) {
    const PacketHeader h{7, 200, 3, true};
    EXPECT_EQ(h.pack(), 7u | 200u << 8 | 3u << 16 | 1u << 24);
    EXPECT_EQ(PacketHeader::unpack(h.pack()), h);
    const Packet p(PacketType::Program, {5, 6}, 1, true);
    EXPECT_EQ(p.length(), 2);
    EXPECT_EQ(p.header.depth, 1);
    std::vector<uint32_t> words(256);
    EXPECT_THROW(Packet(0x40, std::span<const uint32_t>(words)), Error);
    EXPECT_NO_THROW(Packet(0x40, std::span<const uint32_t>(words.data(), 255)));
}

TEST(Packets, ProgramsLoadWhereTheirDepthCounterRunsOut) {
    TestChain t;
    const uint32_t vs = t.programs.add(pass_vertex_shader()), fs = t.programs.add(uv_fragment_shader());
    EXPECT_EQ(t.programs.add(pass_vertex_shader()), vs);  // same shader, same handle

    // Depth 1: v0 decrements and forwards, v1 loads and absorbs.
    EXPECT_TRUE(t.chain.send(Packet(PacketType::Program, {vs}, 1)).empty());
    EXPECT_FALSE(t.v0->program().valid());
    ASSERT_TRUE(t.v1->program().valid());
    EXPECT_EQ(t.v1->program().name(), "pass_uv_pos4");
    EXPECT_EQ(t.v0->packets_received(), 1u);
    EXPECT_EQ(t.raster->packets_received(), 0u);

    // Depth 0 loads at the first unit.
    t.chain.send(Packet(PacketType::Program, {vs}, 0));
    EXPECT_EQ(t.v0->loads(), 1u);
    EXPECT_EQ(t.v1->loads(), 1u);

    // A depth beyond the pipeline's shading units leaves the end, its counter spent on each.
    const auto left = t.chain.send(Packet(PacketType::Program, {fs}, 5));
    ASSERT_EQ(left.size(), 1u);
    EXPECT_EQ(left[0].header.depth, 2);  // 5 - 3 shading stages
}

TEST(Packets, BroadcastReachesEveryParallelCopy) {
    TestChain t;
    const uint32_t fs = t.programs.add(uv_fragment_shader()), other = t.programs.add(depth_bias_fragment_shader());
    t.chain.send(Packet(PacketType::Program, {fs}, 2, /*broadcast=*/true));
    for (ShadingUnit* u : t.frag) {
        ASSERT_TRUE(u->program().valid()) << u->name();
        EXPECT_EQ(u->program().name(), "uv_checker");
    }
    // Without the flag only one copy gets it.
    t.chain.send(Packet(PacketType::Program, {other}, 2, false));
    EXPECT_EQ(t.frag[0]->program().name(), "uv_depth_bias");
    EXPECT_EQ(t.frag[1]->program().name(), "uv_checker");
    EXPECT_EQ(t.frag[2]->program().name(), "uv_checker");
}

TEST(Packets, UnknownPacketsPassThroughUnchanged) {
    TestChain t;
    const Packet odd(0x77, {1, 2, 3, 0xdeadbeef}, 4, false);
    const auto left = t.chain.send(odd);
    ASSERT_EQ(left.size(), 1u);
    EXPECT_EQ(left[0], odd);  // type, length, depth counter, broadcast flag and words
    EXPECT_EQ(t.v0->packets_received(), 1u);
    EXPECT_EQ(t.frag[0]->packets_received(), 1u);
    EXPECT_EQ(t.frag[1]->packets_received(), 0u);
    const Packet loud(0x78, {9}, 0, true);
    const auto out = t.chain.send(loud);
    ASSERT_EQ(out.size(), 1u);  // the parallel streams re-join
    EXPECT_EQ(out[0], loud);
    for (ShadingUnit* u : t.frag) EXPECT_GE(u->packets_received(), 1u);
    EXPECT_EQ(t.frag[2]->packets_received(), 1u);
}

TEST(Packets, ShaderBeyondAUnitsCapabilitiesIsAClearError) {
    UnitCaps tiny;
    tiny.max_temporaries = 1;
    TestChain t(tiny);
    const uint32_t fs = t.programs.add(uv_fragment_shader());
    try {
        t.chain.send(Packet(PacketType::Program, {fs}, 2, true));
        FAIL() << "expected smash::Error";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("uv_checker"), std::string::npos) << m;
        EXPECT_NE(m.find("temporary registers"), std::string::npos) << m;
        EXPECT_NE(m.find("fragment copy 0"), std::string::npos) << m;
    }
    EXPECT_FALSE(t.frag[0]->program().valid());
    EXPECT_GT(program_info(uv_fragment_shader().program()).temporaries, 1);

    // Through a context: a fragment unit with 4 constant registers cannot hold kd and ks.
    ContextOptions o;
    o.width = o.height = 16;
    o.fragment_caps.max_constants = 4;
    Context ctx(o);
    examples::SphereScene scene(4, 4);
    EXPECT_NO_THROW(ctx.bind(scene.vertex_shader));
    try {
        ctx.bind(scene.fragment_shader);
        FAIL() << "expected smash::Error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("constant-register"), std::string::npos) << e.what();
    }
}

TEST(Packets, TwoVertexUnitsChainAndTheFragmentUnitMovesToDepthTwo) {
    // clang-format off
    SmShader swap = SmBeginShader(1, "swap_uv"); {
        SmInputTexCoord2f t;
        SmInputPoint4f p;
        SmOutputTexCoord2f to;
        SmOutputPoint4f po;
        to = SmTexCoord2f(t.y(), t.x());
        po = p;
    } SmEndShader();
    // clang-format on
    // clang-format off
    SmShader frag2 = SmBeginShader(2, "uv_at_depth_2"); {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor4f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        c = SmColor4f(t.x(), t.y(), 0, 1);
        oz = z;
        oxy = xy;
    } SmEndShader();
    // clang-format on
    ContextOptions o;
    o.width = o.height = 64;
    o.vertex_units = 2;
    Context ctx(o);
    ctx.bind(pass_vertex_shader());
    ctx.bind(swap);
    ctx.bind(frag2);
    draw(ctx, {at_window(0, 0, 0, 0.25f, 0.75f), at_window(64, 0, 0, 0.25f, 0.75f), at_window(0, 64, 0, 0.25f, 0.75f)});
    const float* px = ctx.framebuffer().color(10, 10);
    EXPECT_EQ(px[0], 0.75f);
    EXPECT_EQ(px[1], 0.25f);
    // clang-format off
    SmShader deep = SmBeginShader(3, "too_deep"); {
        SmInputParam1f x;
        SmOutputParam1f y;
        y = x;
    } SmEndShader();
    // clang-format on
    try {
        ctx.bind(deep);
        FAIL() << "expected smash::Error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("depths 0..2"), std::string::npos) << e.what();
    }
}

TEST(Binding, AttributesChangedAfterBindAreSeenByTheNextDraw) {
    SmAttributeColor3f tint("tint");
    tint = glm::vec3(0.25f, 0.5f, 1.0f);
    // clang-format off
    SmShader f = SmBeginShader(1, "tinted"); {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor3f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        c = tint;
        oz = z;
        oxy = xy;
    } SmEndShader();
    // clang-format on
    auto ctx = make_context(32, 32, 2, 16);
    ctx.bind(pass_vertex_shader());
    ctx.bind(f);
    const std::vector<V> tri = {at_window(0, 0, 0, 0, 0, 0, 0, 32, 32), at_window(32, 0, 0, 0, 0, 0, 0, 32, 32),
                                at_window(0, 32, 0, 0, 0, 0, 0, 32, 32)};
    draw(ctx, tri);
    EXPECT_EQ(ctx.framebuffer().color(4, 4)[1], 0.5f);
    EXPECT_EQ(ctx.framebuffer().color(4, 4)[3], 1.0f);  // Color3f: alpha 1
    tint = glm::vec3(0.25f, 0.125f, 1.0f);
    draw(ctx, tri);
    EXPECT_EQ(ctx.framebuffer().color(4, 4)[1], 0.125f);
}

TEST(Binding, DrawWithoutAShaderOrWithMismatchedStagesIsAClearError) {
    // The fragment shader takes 2 interpolated words; phong0 sends 11.
    examples::SphereScene scene(4, 4);
    auto ctx = make_context(32, 32);
    scene.bind(ctx);
    ctx.bind(uv_fragment_shader());
    try {
        ctx.draw_elements(Primitive::Triangles, 3, scene.mesh.indices.data());
        FAIL() << "expected smash::Error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("interpolated words"), std::string::npos) << e.what();
    }
}

namespace {

struct CheckerTexture {
    SmTexture2D<3> tex{"checker", SmSampler::with(Wrap::Repeat, Filter::Nearest, MipFilter::None)};
    CheckerTexture() {
        std::vector<float> texels;
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) texels.insert(texels.end(), {float(x) / 4, float(y) / 4, 0.5f});
        tex.load(texels.data(), 4, 4);
    }
};

}  // namespace

TEST(Binding, UnitsWithoutTexturesRefuseShadersThatSampleOne) {
    CheckerTexture checker;
    // clang-format off
    SmShader v = SmBeginShader(0, "vertex_lookup"); {
        SmInputTexCoord2f t;
        SmInputPoint4f p;
        SmOutputTexCoord2f to;
        SmOutputPoint4f po;
        to = checker.tex[t](0, 1);
        po = p;
    } SmEndShader();
    // clang-format on
    EXPECT_TRUE(program_info(v.program()).textures);
    EXPECT_FALSE(program_info(pass_vertex_shader().program()).textures);
    TestChain t(UnitCaps{4096, 4096, 1 << 20, false});
    try {
        t.chain.send(Packet(PacketType::Program, {t.programs.add(v)}, 0, true));
        FAIL() << "expected smash::Error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("texture"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("vertex_lookup"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(t.v0->program().valid());
    // The default context's vertex units have no texture units either.
    EXPECT_FALSE(ContextOptions().vertex_caps.textures);
    EXPECT_TRUE(ContextOptions().fragment_caps.textures);
}

TEST(Binding, TexturedFragmentShaderSamplesItsBoundTexture) {
    CheckerTexture checker;
    // clang-format off
    SmShader f = SmBeginShader(1, "textured"); {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor3f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        c = checker.tex[t];
        oz = z;
        oxy = xy;
    } SmEndShader();
    // clang-format on
    auto ctx = make_context(32, 32);
    ctx.bind(pass_vertex_shader());
    ctx.bind(f);
    // u = x / 32, v = y / 32 across the framebuffer.
    draw(ctx, {at_window(0, 0, 0, 0, 0, 0, 0, 32, 32), at_window(32, 0, 0, 1, 0, 0, 0, 32, 32),
               at_window(32, 32, 0, 1, 1, 0, 0, 32, 32), at_window(0, 0, 0, 0, 0, 0, 0, 32, 32),
               at_window(32, 32, 0, 1, 1, 0, 0, 32, 32), at_window(0, 32, 0, 0, 1, 0, 0, 32, 32)});
    for (int y = 0; y < 32; y += 3)
        for (int x = 0; x < 32; x += 3) {
            const float* px = ctx.framebuffer().color(x, y);
            EXPECT_EQ(px[0], float(x / 8) / 4) << x << ", " << y;
            EXPECT_EQ(px[1], float(y / 8) / 4) << x << ", " << y;
        }
}

// MIP level selection needs screen-space derivatives over 2x2 quads: the fragment unit keeps
// whole quads (helper lanes included) in the quad-major lane order the kernels expect.
// The level comes from the screen-space derivatives of t: analytic ones from the interpolation
// planes (the default: no helper lanes) or 2x2 quad differences; on this affine triangle they agree.
TEST(Binding, MipLevelsFollowTheScreenDerivatives) {
    // Stripes 4 texels wide: levels 0-2 keep them (level 2: one texel each), level 3 averages to 0.5.
    SmTexture2D<1> stripes("stripes", SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Nearest));
    std::vector<float> texels(256 * 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 256; ++x) texels[y * 256 + x] = float((x / 4) % 2);
    stripes.load(texels.data(), 256, 4);
    // clang-format off
    SmShader f = SmBeginShader(1, "mip_stripes"); {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor3f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        c = SmColor3f(stripes[t].x(), 0, 0);
        oz = z;
        oxy = xy;
    } SmEndShader();
    // clang-format on
    for (bool analytic : {true, false})
        for (int texels_per_pixel : {4, 8}) {
            pipeline::ContextOptions o;
            o.width = o.height = 64, o.threads = 2, o.tile_size = 16, o.analytic_derivatives = analytic;
            pipeline::Context ctx(o);
            ctx.bind(pass_vertex_shader());
            ctx.bind(f);
            const float u1 = 64.0f * texels_per_pixel / 256;  // u at window x = 64
            // A triangle with a slanted edge, so that quads along it are partly covered.
            draw(ctx, {at_window(0, 0, 0, 0, 0.5f, 0, 0, 64, 64), at_window(64, 0, 0, u1, 0.5f, 0, 0, 64, 64),
                       at_window(0, 61, 0, 0, 0.5f, 0, 0, 64, 64)});
            size_t checked = 0;
            for (int y = 0; y < 64; ++y)
                for (int x = 0; x < 64; ++x) {
                    const float* px = ctx.framebuffer().color(x, y);
                    if (px[3] == 0) continue;
                    ++checked;
                    if (texels_per_pixel == 8) ASSERT_NEAR(px[0], 0.5f, 1e-6) << x << ", " << y;  // level 3
                    else ASSERT_NEAR(px[0], float(x % 2), 1e-3) << x << ", " << y;                // level 2
                }
            EXPECT_GT(checked, 1500u);
            if (analytic) EXPECT_EQ(ctx.stats().lanes_shaded, ctx.stats().fragments_shaded) << "no helper lanes";
            else EXPECT_GT(ctx.stats().lanes_shaded, ctx.stats().fragments_shaded) << "helper lanes of partial quads";
        }
}

// Context::bind binds for that context only: two contexts with different fragment shaders draw
// alternately with their own; a later SmBindShader reaches both (the paper's one pipeline).
TEST(Binding, EachContextKeepsItsOwnShadersAndSmBindShaderReachesAll) {
    auto constant = [](const char* name, float red) {
        // clang-format off
        SmShader f = SmBeginShader(1, name); {
            SmInputTexCoord2f t;
            SmInputParam1f z;
            SmInputParam2us xy;
            SmOutputColor3f c;
            SmOutputParam1f oz;
            SmOutputParam2us oxy;
            c = SmColor3f(red, 0, 0);
            oz = z;
            oxy = xy;
        } SmEndShader();
        // clang-format on
        return f;
    };
    const SmShader quarter = constant("red_quarter", 0.25f), half = constant("red_half", 0.5f),
                   one = constant("red_one", 1);
    auto a = make_context(16, 16), b = make_context(16, 16);
    a.bind(pass_vertex_shader()), a.bind(quarter);
    b.bind(pass_vertex_shader()), b.bind(half);
    const std::vector<V> tri = {at_window(0, 0, 0, 0, 0, 0, 0, 16, 16), at_window(16, 0, 0, 0, 0, 0, 0, 16, 16),
                                at_window(0, 16, 0, 0, 0, 0, 0, 16, 16)};
    for (int round = 0; round < 2; ++round) {
        draw(a, tri), draw(b, tri);
        EXPECT_EQ(a.framebuffer().color(2, 2)[0], 0.25f) << "round " << round;
        EXPECT_EQ(b.framebuffer().color(2, 2)[0], 0.5f) << "round " << round;
    }
    SmBindShader(one);
    draw(a, tri), draw(b, tri);
    EXPECT_EQ(a.framebuffer().color(2, 2)[0], 1.0f);
    EXPECT_EQ(b.framebuffer().color(2, 2)[0], 1.0f);
}
