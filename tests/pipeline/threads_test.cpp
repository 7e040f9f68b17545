// Determinism: the same frame, bit for bit, for 1, 2 and 3 threads, and frame after frame.
#include <gtest/gtest.h>

#include <random>

#include "pipeline/pipeline_helpers.hpp"
#include "sphere_scene.hpp"

using namespace smash;
using namespace smash::pipeline;
using namespace smash::test;

namespace {

struct Frame {
    std::vector<float> color, depth;
    Stats stats;
};

}  // namespace

TEST(Threads, SphereFramesAreBitIdenticalForAnyThreadCount) {
    examples::SphereScene scene;
    std::vector<Frame> frames;
    for (int threads : {1, 2, 3}) {
        ContextOptions o;
        o.width = 320, o.height = 180, o.threads = threads, o.tile_size = 16;
        Context ctx(o);
        scene.bind(ctx);
        for (int repeat = 0; repeat < 2; ++repeat) {
            ctx.reset_stats();
            scene.frame(ctx);
            frames.push_back({copy_of(ctx.framebuffer().color()), copy_of(ctx.framebuffer().depth()), ctx.stats()});
        }
    }
    size_t lit = 0;
    for (size_t i = 3; i < frames[0].color.size(); i += 4) lit += frames[0].color[i] == 1.0f;
    EXPECT_GT(lit, 8000u);
    for (size_t f = 1; f < frames.size(); ++f) {
        EXPECT_TRUE(same_bits(frames[0].color, frames[f].color)) << "colour of frame " << f;
        EXPECT_TRUE(same_bits(frames[0].depth, frames[f].depth)) << "depth of frame " << f;
        EXPECT_EQ(frames[0].stats.fragments_shaded, frames[f].stats.fragments_shaded);
        EXPECT_EQ(frames[0].stats.fragments_early_z_rejected, frames[f].stats.fragments_early_z_rejected);
        EXPECT_EQ(frames[0].stats.triangles_hidden, frames[f].stats.triangles_hidden);
    }
    // Skipped work is counted: the fragment shader never reads uv, so it is not computed.
    EXPECT_EQ(frames[0].stats.vertex_words_skipped, 2 * frames[0].stats.vertices_shaded);
    EXPECT_GT(frames[0].stats.tiles_empty, 0u);
    EXPECT_GT(frames[0].stats.triangles_hidden, 0u);  // the sphere's back behind its front
}

TEST(Threads, OverlappingTrianglesInSubmissionOrderForAnyThreadCount) {
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> pos(-1.3f, 1.3f), tex(0, 1), depth(-1, 1);
    std::vector<V> verts;
    for (int i = 0; i < 3 * 2000; ++i) verts.push_back({tex(rng), tex(rng), pos(rng), pos(rng), depth(rng), 1});
    std::vector<std::vector<float>> colors;
    for (int threads : {1, 2, 3}) {
        for (DepthFunc f : {DepthFunc::Always, DepthFunc::LEqual}) {
            auto ctx = make_context(200, 120, threads, 16);
            ctx.depth_test(true);
            ctx.depth_func(f);
            draw(ctx, verts);
            colors.push_back(copy_of(ctx.framebuffer().color()));
        }
    }
    EXPECT_FALSE(same_bits(colors[0], colors[1]));  // depth function matters in this scene
    for (size_t i = 2; i < colors.size(); ++i) EXPECT_TRUE(same_bits(colors[i % 2], colors[i])) << i;
}

TEST(Threads, PackedFragmentsGiveTheSamePictureAsWholeBlocks) {
    examples::SphereScene scene(60, 80);
    std::vector<Frame> frames;
    // Packed and whole blocks in submission order (the sphere's back faces before the front ones
    // over them in some tiles: fragments covered again), then packed with front faces first.
    for (int v = 0; v < 3; ++v) {
        ContextOptions o;
        o.width = 320, o.height = 180, o.threads = 2, o.tile_size = 32, o.pack_fragments = v != 1;
        o.front_first = v == 2;
        Context ctx(o);
        scene.bind(ctx);
        scene.frame(ctx);
        frames.push_back({copy_of(ctx.framebuffer().color()), copy_of(ctx.framebuffer().depth()), ctx.stats()});
    }
    for (int v = 1; v < 3; ++v) {
        EXPECT_TRUE(same_bits(frames[0].color, frames[v].color)) << v;
        EXPECT_TRUE(same_bits(frames[0].depth, frames[v].depth)) << v;
    }
    // Front faces first: the back faces lie behind the depth buffer and are skipped unrasterized.
    EXPECT_GT(frames[2].stats.triangles_hidden, frames[0].stats.triangles_hidden);
    EXPECT_LT(frames[2].stats.fragments_covered, frames[0].stats.fragments_covered);
    EXPECT_LT(frames[2].stats.fragments_overdrawn, frames[0].stats.fragments_overdrawn);
    EXPECT_EQ(frames[2].stats.fragments_shaded, frames[0].stats.fragments_shaded);
    // Packed lanes drop the fragments that later ones of the same tile overwrite; blocks shade them.
    EXPECT_GT(frames[0].stats.fragments_overdrawn, 0u);
    EXPECT_EQ(frames[1].stats.fragments_overdrawn, 0u);
    EXPECT_EQ(frames[0].stats.fragments_shaded + frames[0].stats.fragments_overdrawn, frames[1].stats.fragments_shaded);
    // Packed: one kernel lane per fragment; blocks: 16 lanes per block, masked ones included.
    EXPECT_EQ(frames[0].stats.lanes_shaded, frames[0].stats.fragments_shaded);
    EXPECT_EQ(frames[1].stats.lanes_shaded, 16 * frames[1].stats.blocks_shaded);
    EXPECT_GT(frames[1].stats.lanes_shaded, 2 * frames[0].stats.lanes_shaded);
}

// Context::timings(): every draw's phases measured, busy time never more than the threads' wall
// time, reset to zero; the same for 1 and 3 threads.
TEST(Threads, TimingsCountEachDrawsPhases) {
    examples::SphereScene scene;
    for (int threads : {1, 3}) {
        ContextOptions o;
        o.width = 320, o.height = 180, o.threads = threads, o.tile_size = 16;
        Context ctx(o);
        scene.bind(ctx);
        EXPECT_EQ(ctx.timings().draws, 0u);
        scene.frame(ctx);
        scene.frame(ctx);
        const PhaseTimes t = ctx.timings();
        EXPECT_EQ(t.draws, ctx.stats().draws) << threads << " threads";
        EXPECT_GT(t.draws, 0u);
        double phases = 0;
        for (int p : {PhaseTimes::vertex, PhaseTimes::setup, PhaseTimes::raster}) {
            EXPECT_GT(t.wall_ms[p], 0) << PhaseTimes::names[p];
            EXPECT_GT(t.busy_ms[p], 0) << PhaseTimes::names[p];
            // Each thread's busy span lies inside the phase's wall time (a clock tick of slack).
            EXPECT_LE(t.busy_ms[p], threads * t.wall_ms[p] + 0.01) << PhaseTimes::names[p];
            phases += t.wall_ms[p];
        }
        EXPECT_LE(phases, t.draw_ms + 0.01);
        EXPECT_NE(to_string(t).find("raster "), std::string::npos);
        ctx.reset_timings();
        EXPECT_EQ(ctx.timings().draws, 0u);
        EXPECT_EQ(ctx.timings().wall_ms[PhaseTimes::raster], 0);
    }
}
