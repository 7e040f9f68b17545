// Deferred clears: tiles are filled on first use or read-back, and tiles that still hold the
// clear values are not cleared again (counted), without changing what a read-back sees.
#include <gtest/gtest.h>

#include <random>

#include "pipeline/pipeline_helpers.hpp"

using namespace smash;
using namespace smash::test;

namespace {

size_t count_rgba(pipeline::Context& ctx, float r, float g, float b, float a) {
    size_t n = 0;
    const auto& c = ctx.framebuffer().color();
    for (size_t i = 0; i < c.size(); i += 4) n += c[i] == r && c[i + 1] == g && c[i + 2] == b && c[i + 3] == a;
    return n;
}

}  // namespace

TEST(Framebuffer, ClearsSkipCleanTilesButReadBackSeesEveryClear) {
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    auto ctx = make_context(64, 48, 2, 16);  // 4 x 3 tiles
    ctx.depth_test(true);
    const size_t all = 64 * 48;
    // A triangle in the bottom-left tile only.
    const std::vector<V> tri = {at_window(1, 1, 0, 0, 0, 0, 0, 64, 48), at_window(12, 1, 0, 0, 0, 0, 0, 64, 48),
                                at_window(1, 12, 0, 0, 0, 0, 0, 64, 48)};
    ctx.clear(true, true);
    EXPECT_EQ(ctx.stats().tile_clears_skipped, 12u);  // the initial contents are the default clear values
    draw(ctx, tri);
    const size_t drawn = all - count_rgba(ctx, 0, 0, 0, 0);
    EXPECT_GT(drawn, 40u);
    ctx.reset_stats();
    ctx.clear(true, true);
    EXPECT_EQ(ctx.stats().tile_clears_skipped, 11u);  // only the drawn tile needs clearing
    EXPECT_EQ(count_rgba(ctx, 0, 0, 0, 0), all);
    for (float z : ctx.framebuffer().depth()) ASSERT_EQ(z, 1.0f);

    // New clear values invalidate every tile.
    ctx.reset_stats();
    ctx.clear_color(0.25f, 0.5f, 0.75f, 1.0f);
    ctx.clear(true, false);
    EXPECT_EQ(ctx.stats().tile_clears_skipped, 0u);
    EXPECT_EQ(count_rgba(ctx, 0.25f, 0.5f, 0.75f, 1.0f), all);
    // Depth alone: the colour stays.
    draw(ctx, tri);
    ctx.clear_depth(0.5f);
    ctx.clear(false, true);
    EXPECT_EQ(count_rgba(ctx, 0.25f, 0.5f, 0.75f, 1.0f), all - drawn);
    for (float z : ctx.framebuffer().depth()) ASSERT_EQ(z, 0.5f);
    // Drawing into a pending tile clears it first.
    ctx.clear_depth(1.0f);
    ctx.clear(true, true);
    draw(ctx, tri);
    EXPECT_EQ(count_rgba(ctx, 0.25f, 0.5f, 0.75f, 1.0f), all - drawn);
}

// A tile whose colour and depth both wait for a clear is drawn in the thread's tile buffers and
// written back at the end; a tile already drawn into is drawn in the framebuffer itself. The same
// triangles in one draw (every tile by buffers) and in two (the second draw's tiles partly in the
// framebuffer), on a framebuffer whose edge tiles are cut in both directions, with clear values
// that are not the defaults and one and two threads: the same bits of colour and depth.
TEST(Framebuffer, TileBuffersAndDirectDrawsAgree) {
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> xy(-4, 74), z(-0.9, 0.9), u(0, 1);
    std::vector<V> tris;
    for (int n = 0; n < 300; ++n) {
        const double cx = xy(rng), cy = xy(rng), d = n % 2 ? 5 : 24;
        for (int k = 0; k < 3; ++k)
            tris.push_back(at_window(cx + d * (u(rng) - 0.5), cy + d * (u(rng) - 0.5), z(rng), float(u(rng)),
                                     float(u(rng)), 0, 0, 70, 50));
    }
    const std::vector<V> first(tris.begin(), tris.begin() + 450), second(tris.begin() + 450, tris.end());
    std::vector<float> color[4], depth[4];
    for (int v = 0; v < 4; ++v) {
        auto ctx = make_context(70, 50, v / 2 + 1, 16);  // 5 x 4 tiles, the last column 6 wide, the last row 2 tall
        ctx.depth_test(true);
        ctx.clear_color(0.25f, 0.5f, 0.75f, 0.125f);
        ctx.clear_depth(0.75f);
        ctx.clear(true, true);
        if (v % 2 == 0) {
            draw(ctx, tris);
        } else {
            draw(ctx, first);
            draw(ctx, second);
        }
        color[v] = copy_of(ctx.framebuffer().color());
        depth[v] = copy_of(ctx.framebuffer().depth());
    }
    size_t cleared = 0, far = 0;
    for (size_t i = 0; i < depth[0].size(); ++i) {
        cleared += color[0][4 * i] == 0.25f && color[0][4 * i + 1] == 0.5f && color[0][4 * i + 2] == 0.75f &&
                   color[0][4 * i + 3] == 0.125f;
        far += depth[0][i] == 0.75f;
    }
    EXPECT_GT(cleared, 100u);
    EXPECT_LT(cleared, 70u * 50u - 1000u);
    EXPECT_EQ(far, cleared);
    for (int v = 1; v < 4; ++v) {
        EXPECT_TRUE(same_bits(color[0], color[v])) << "variant " << v;
        EXPECT_TRUE(same_bits(depth[0], depth[v])) << "variant " << v;
    }
}
