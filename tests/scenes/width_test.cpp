// Frames are the same bit for bit at every SIMD width: every example scene in the accurate tier,
// two views, drawn with kernels of 4, 8 and 16 lanes a step (each width the host runs), with
// exact per-pixel derivatives and with 2x2 quad derivatives (helper lanes), colour and depth
// compared float for float. And the knob that forces the width: ContextOptions::simd_width and
// SMASH_SIMD_WIDTH, with their errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "harness.hpp"
#include "smash/error.hpp"
#include "smash/jit/kernel.hpp"

namespace smash::scene_test {
namespace {

std::vector<int> host_widths() {
    std::vector<int> w;
    for (int width : {4, 8, 16})
        if (jit::width_supported(width)) w.push_back(width);
    return w;
}

pipeline::ContextOptions options(int simd_width, bool analytic_derivatives) {
    pipeline::ContextOptions o;
    o.width = width, o.height = height, o.threads = 2;
    o.simd_width = simd_width;
    o.analytic_derivatives = analytic_derivatives;
    o.optimization = jit::Optimization::Full;
    return o;
}

struct Frame {
    std::vector<float> rgba, depth;
};

Frame draw(examples::Scene& scene, pipeline::Context& ctx, const examples::View& view) {
    scene.prepare(view);
    scene.frame(ctx);
    Frame f;
    f.rgba.resize(size_t(4) * ctx.width() * ctx.height());
    f.depth.resize(size_t(ctx.width()) * ctx.height());
    ctx.read_color(f.rgba.data());
    ctx.read_depth(f.depth.data());
    return f;
}

// Pixels whose colour or depth differ in any bit, and the first of them.
struct Difference {
    size_t pixels = 0;
    int x = -1, y = -1;
};

Difference compare(const Frame& a, const Frame& b) {
    Difference d;
    for (size_t p = 0; p < a.depth.size(); ++p) {
        const bool same = std::memcmp(&a.rgba[4 * p], &b.rgba[4 * p], 4 * sizeof(float)) == 0 &&
                          std::memcmp(&a.depth[p], &b.depth[p], sizeof(float)) == 0;
        if (same) continue;
        if (d.pixels++ == 0) d.x = int(p % width), d.y = int(p / width);
    }
    return d;
}

size_t covered(const Frame& f) {
    size_t n = 0;
    for (float z : f.depth) n += z < 1.0f;
    return n;
}

class FramesAcrossWidths : public testing::Test {
protected:
    void SetUp() override {
        if (std::getenv("SMASH_SIMD_WIDTH")) GTEST_SKIP() << "SMASH_SIMD_WIDTH forces one width for every context";
        if (host_widths().size() < 2)
            GTEST_SKIP() << jit::host_cpu() << " runs one SIMD width only: nothing to compare";
    }
};

TEST_F(FramesAcrossWidths, EverySceneIsBitIdenticalInTheAccurateTier) {
    const std::vector<int> widths = host_widths();
    for (const examples::SceneInfo& info : examples::scene_list())
        for (bool analytic : {true, false}) {
            const std::string label =
                std::string(info.name) + (analytic ? ", per-pixel derivatives" : ", quad derivatives");
            SCOPED_TRACE(label);
            std::vector<std::vector<Frame>> frames;  // [width][view]
            for (int w : widths) {
                std::unique_ptr<examples::Scene> scene = examples::make_scene(info.name, ir::Tier::Accurate);
                pipeline::Context ctx(options(w, analytic));
                ASSERT_EQ(ctx.simd_width(), w);
                scene->bind(ctx);
                frames.emplace_back();
                for (const NamedView& v : views(*scene)) frames.back().push_back(draw(*scene, ctx, v.view));
            }
            const std::vector<NamedView> vs = views(*examples::make_scene(info.name, ir::Tier::Accurate));
            for (size_t v = 0; v < vs.size(); ++v) {
                EXPECT_GT(covered(frames[0][v]), size_t(width * height / 50))
                    << vs[v].name << ": the scene should be in view";
                for (size_t k = 1; k < widths.size(); ++k) {
                    const Difference d = compare(frames[0][v], frames[k][v]);
                    std::printf("%-10s %-26s %-11s %2d vs %2d lanes: %zu of %d pixels differ\n", info.name,
                                analytic ? "per-pixel derivatives" : "quad derivatives", vs[v].name, widths[0],
                                widths[k], d.pixels, width * height);
                    EXPECT_EQ(d.pixels, 0u) << vs[v].name << ", " << widths[0] << " against " << widths[k]
                                            << " lanes: first at (" << d.x << ", " << d.y << ")";
                }
            }
        }
}

// The knob reaches the kernels: a context at each width compiles (or loads) kernels of its own,
// and the widest is the default.
TEST_F(FramesAcrossWidths, TheWidthOptionSelectsTheKernels) {
    jit::forget_process_kernels();
    std::unique_ptr<examples::Scene> scene = examples::make_scene("marble", ir::Tier::Accurate);
    const examples::View view = views(*scene)[0].view;
    for (int w : host_widths()) {
        const jit::CacheStats before = jit::cache_stats();
        pipeline::Context ctx(options(w, true));
        scene->bind(ctx);
        draw(*scene, ctx, view);
        const jit::CacheStats after = jit::cache_stats();
        EXPECT_EQ(after.misses + after.disk_hits - before.misses - before.disk_hits, 2u)
            << w << " lanes: the vertex and fragment kernels of this width are new to the process";
    }
    pipeline::Context widest(options(0, true));
    EXPECT_EQ(widest.simd_width(), jit::host_width());
}

// setenv / unsetenv around one test body.
class ScopedEnvironment {
public:
    ScopedEnvironment(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
    ~ScopedEnvironment() { unsetenv(name_); }

private:
    const char* name_;
};

std::string construction_error(const pipeline::ContextOptions& o) {
    try {
        pipeline::Context ctx(o);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST_F(FramesAcrossWidths, TheEnvironmentForcesTheWidth) {
    const std::vector<int> widths = host_widths();
    ScopedEnvironment env("SMASH_SIMD_WIDTH", std::to_string(widths[0]).c_str());
    pipeline::Context ctx(options(widths.back(), true));  // the environment wins over the option
    EXPECT_EQ(ctx.simd_width(), widths[0]);
}

TEST(SimdWidth, BadValuesAreClearErrors) {
    if (std::getenv("SMASH_SIMD_WIDTH")) GTEST_SKIP() << "SMASH_SIMD_WIDTH is set for the whole run";
    for (const char* bad : {"abc", "32", "0", "8x", " 8", "-4", "16.0"}) {
        ScopedEnvironment env("SMASH_SIMD_WIDTH", bad);
        const std::string e = construction_error(options(0, true));
        EXPECT_NE(e.find("SMASH_SIMD_WIDTH='" + std::string(bad) + "' is not a SIMD width: use 4, 8 or 16"),
                  std::string::npos)
            << "'" << bad << "': " << e;
    }
    for (int bad : {1, 2, 5, 12, 32, -8}) {
        const std::string e = construction_error(options(bad, true));
        EXPECT_NE(e.find("ContextOptions::simd_width = " + std::to_string(bad) + " is not a SIMD width"),
                  std::string::npos)
            << bad << ": " << e;
    }
    for (int w : {4, 8, 16}) {
        const std::string e = construction_error(options(w, true));
        if (jit::width_supported(w)) {
            EXPECT_EQ(e, "") << w;
        } else {
            EXPECT_NE(e.find("cannot run " + std::to_string(w) + " lanes a step"), std::string::npos) << w << ": " << e;
        }
    }
}

}  // namespace
}  // namespace smash::scene_test
