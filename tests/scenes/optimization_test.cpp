// The JIT's optimisation levels (jit::Optimization) give the same frames bit for bit: every
// example scene, both precision tiers, two views, drawn by a context compiling Quick kernels, one
// interpreting them (Interpret: the interpreter where it runs the program, Quick elsewhere) and
// one compiling Full kernels; and a context on Auto starts interpreted and swaps to Full kernels
// between draws.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "harness.hpp"
#include "smash/jit/kernel.hpp"

namespace smash::scene_test {
namespace {

std::vector<float> draw(examples::Scene& scene, pipeline::Context& ctx, const examples::View& view) {
    scene.prepare(view);
    scene.frame(ctx);
    std::vector<float> rgba(size_t(4) * ctx.width() * ctx.height());
    ctx.read_color(rgba.data());
    return rgba;
}

pipeline::ContextOptions options(jit::Optimization o) {
    pipeline::ContextOptions c;
    c.width = width, c.height = height, c.threads = 2;
    c.optimization = o;
    return c;
}

size_t differing_floats(const std::vector<float>& a, const std::vector<float>& b) {
    size_t n = 0;
    for (size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
    return n;
}

TEST(Optimization, QuickInterpretedAndFullKernelsDrawTheSameFrames) {
    if (std::getenv("SMASH_JIT_OPT")) GTEST_SKIP() << "SMASH_JIT_OPT forces one level for every compile";
    size_t interpreted = 0;
    for (const examples::SceneInfo& info : examples::scene_list())
        for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
            SCOPED_TRACE(std::string(info.name) + " " + ir::to_string(tier));
            // Kernels found in the process would be shared: each level compiles its own.
            jit::forget_process_kernels();
            std::unique_ptr<examples::Scene> quick_scene = examples::make_scene(info.name, tier);
            pipeline::Context quick(options(jit::Optimization::Quick));
            quick_scene->bind(quick);
            const size_t before = jit::cache_stats().interpreted;
            std::unique_ptr<examples::Scene> interpreted_scene = examples::make_scene(info.name, tier);
            pipeline::Context interpret(options(jit::Optimization::Interpret));
            interpreted_scene->bind(interpret);
            std::unique_ptr<examples::Scene> full_scene = examples::make_scene(info.name, tier);
            pipeline::Context full(options(jit::Optimization::Full));
            full_scene->bind(full);
            for (const NamedView& v : views(*quick_scene)) {
                const std::vector<float> a = draw(*quick_scene, quick, v.view), b = draw(*full_scene, full, v.view);
                EXPECT_EQ(differing_floats(a, b), 0u) << v.name << ": Quick against Full";
                const std::vector<float> c = draw(*interpreted_scene, interpret, v.view);
                EXPECT_EQ(differing_floats(c, b), 0u) << v.name << ": Interpret against Full";
            }
            interpreted += jit::cache_stats().interpreted - before;
        }
    // The accurate tier of the scenes without noise runs interpreted wherever the host has an
    // interpreter for its width (every x86-64 CPU with AVX2 and FMA, or AVX-512).
    if (jit::interpreted_width(jit::host_width())) {
        EXPECT_GT(interpreted, 0u) << "no scene's kernel was interpreted";
    }
}

TEST(Optimization, AutoSwapsToFullKernelsBetweenDraws) {
    if (std::getenv("SMASH_JIT_OPT")) GTEST_SKIP() << "SMASH_JIT_OPT forces one level for every compile";
    jit::set_cache_options([] {
        jit::CacheOptions o = jit::cache_options();
        o.enabled = false;  // a disk hit would give a Full kernel at once
        return o;
    }());
    // Background compiles that earlier tests queued would finish during this one and be counted.
    jit::wait_for_background_compiles();
    jit::forget_process_kernels();
    const jit::CacheStats s0 = jit::cache_stats();
    std::unique_ptr<examples::Scene> scene = examples::make_scene("phong", ir::Tier::Accurate);
    pipeline::Context ctx(options(jit::Optimization::Auto));
    scene->bind(ctx);
    const NamedView v = views(*scene)[0];
    const std::vector<float> first = draw(*scene, ctx, v.view);
    const jit::CacheStats s = jit::cache_stats();
    EXPECT_GE(s.misses - s0.misses, 2u);
    if (jit::interpreted_width(jit::host_width())) {
        EXPECT_EQ(s.interpreted - s0.interpreted, s.misses - s0.misses) << "Auto's first kernels are interpreted";
    }
    jit::wait_for_background_compiles();
    EXPECT_EQ(jit::cache_stats().upgraded - s0.upgraded, s.misses - s0.misses)
        << "every first kernel gets its Full build";
    const std::vector<float> second = draw(*scene, ctx, v.view);
    EXPECT_EQ(differing_floats(first, second), 0u);
    // The next context finds the Full kernels in the process.
    pipeline::Context again(options(jit::Optimization::Auto));
    scene->bind(again);
    EXPECT_EQ(differing_floats(draw(*scene, again, v.view), first), 0u);
    EXPECT_EQ(jit::cache_stats().misses, s.misses);
}

}  // namespace
}  // namespace smash::scene_test
