// Counters that report work the pipeline did not finish: lanes a shader loop's iteration limit
// forced out, in the vertex and the fragment stage.
#include <gtest/gtest.h>

#include "pipeline_helpers.hpp"

using namespace smash;
using namespace smash::pipeline;
using namespace smash::test;

namespace {

// A full-window square of 2 triangles in a 32x32 window.
const std::vector<V> square = {at_window(0, 0, 0, 0, 0, 0, 0, 32, 32),   at_window(32, 0, 0, 1, 0, 0, 0, 32, 32),
                               at_window(32, 32, 0, 1, 1, 0, 0, 32, 32), at_window(0, 0, 0, 0, 0, 0, 0, 32, 32),
                               at_window(32, 32, 0, 1, 1, 0, 0, 32, 32), at_window(0, 32, 0, 0, 1, 0, 0, 32, 32)};

// A fragment shader whose loop never ends on any pixel (z >= 0 everywhere), or ends at once.
SmShader looping_fragment_shader(bool endless) {
    // clang-format off
    SmShader f = SmBeginShader(1, endless ? "endless_fragment" : "bounded_fragment"); {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor4f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        SmRegParam1f i = 0.0;
        SmWHILE(z > (endless ? -1.0 : 2.0)); {
            i += 1.0;
        } SmENDWHILE();
        c = SmColor4f(i, t.x(), 0, 1);
        oz = z;
        oxy = xy;
    } SmEndShader();
    // clang-format on
    f.set_loop_limit(5);
    return f;
}

}  // namespace

TEST(Stats, CountsFragmentsALoopLimitForcedOut) {
    auto ctx = make_context(32, 32);
    ctx.bind(pass_vertex_shader());
    ctx.bind(looping_fragment_shader(true));
    draw(ctx, square);
    const Stats& s = ctx.stats();
    EXPECT_EQ(s.fragments_shaded, 32u * 32u);
    EXPECT_EQ(s.lanes_loop_limited, s.fragments_shaded) << "every shaded pixel's loop hit the limit";
    EXPECT_EQ(ctx.framebuffer().color(7, 9)[0], 5.0f) << "the loop ran its 5 iterations, then stopped";
    EXPECT_NE(to_string(s).find("lanes_loop_limited 1024\n"), std::string::npos) << to_string(s);

    ctx.reset_stats();
    ctx.bind(looping_fragment_shader(false));
    draw(ctx, square);
    EXPECT_EQ(ctx.stats().lanes_loop_limited, 0u) << "a loop that ends forces nothing out";
    EXPECT_EQ(ctx.stats().fragments_shaded, 32u * 32u);
}

TEST(Stats, CountsVerticesALoopLimitForcedOut) {
    // clang-format off
    SmShader v = SmBeginShader(0, "endless_vertex"); {
        SmInputTexCoord2f t;
        SmInputPoint4f p;
        SmOutputTexCoord2f to;
        SmOutputPoint4f po;
        SmRegParam1f i = 0.0;
        SmWHILE(p.w() > 0); {  // w = 1 at every vertex
            i += 1.0;
        } SmENDWHILE();
        to = t * (i / 3.0);
        po = p;
    } SmEndShader();
    // clang-format on
    v.set_loop_limit(3);
    auto ctx = make_context(32, 32);
    ctx.bind(v);
    ctx.bind(uv_fragment_shader());
    draw(ctx, square);
    EXPECT_EQ(ctx.stats().vertices_shaded, 6u);
    EXPECT_EQ(ctx.stats().lanes_loop_limited, 6u);
    EXPECT_EQ(ctx.stats().fragments_shaded, 32u * 32u) << "the vertices' outputs are what the loop held";
}
