// Multisampling (ContextOptions::samples): the option, coverage per sample with the top-left rule
// on edges through sample positions, centroid shading, the fast path's bits, the resolve of depth,
// determinism across threads, and the C API's flags.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include <smash/pipeline/pipeline.hpp>
#include <smash/sm.h>

#include "pipeline/pipeline_helpers.hpp"

namespace smash {
namespace {

using pipeline::Context;
using pipeline::ContextOptions;
using test::at_window;
using test::V;

Context make(int w, int h, int samples, int threads = 1) {
    ContextOptions o;
    o.width = w, o.height = h, o.threads = threads, o.samples = samples;
    return Context(o);
}

// The standard positions again, independently of the pipeline: sixteenths of a pixel from the
// upper-left corner, y down (Vulkan's table), here with y up from the lower-left corner.
struct Sample {
    double x, y;
};
std::vector<Sample> positions(int samples) {
    static const int x4[4] = {6, 14, 2, 10}, y4[4] = {2, 6, 10, 14};
    static const int x8[8] = {9, 7, 13, 5, 3, 1, 11, 15}, y8[8] = {5, 11, 9, 3, 13, 7, 15, 1};
    std::vector<Sample> p;
    for (int k = 0; k < samples; ++k)
        p.push_back({(samples == 4 ? x4[k] : x8[k]) / 16.0, 1 - (samples == 4 ? y4[k] : y8[k]) / 16.0});
    return p;
}

// Whether window point (px, py) lies in the counter-clockwise triangle a b c under the top-left
// rule (y up: a point on an edge belongs to it for a left edge, going down, or a top edge, going
// left). Exact for points and vertices on the 1/256 grid (products of multiples of 1/256 below
// 2^20 pixels are exact in double).
bool inside(const double (*v)[2], double px, double py) {
    for (int k = 0; k < 3; ++k) {
        const double* p = v[(k + 1) % 3];
        const double* q = v[(k + 2) % 3];
        const double dx = q[0] - p[0], dy = q[1] - p[1];
        const double e = dx * (py - p[1]) - dy * (px - p[0]);
        if (e < 0 || (e == 0 && !(dy < 0 || (dy == 0 && dx < 0)))) return false;
    }
    return true;
}

// Counter-clockwise order of a triangle given either way.
void ccw(double (*v)[2]) {
    const double area = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1]);
    if (area < 0) std::swap(v[1], v[2]);
}

TEST(Msaa, SamplesOptionRefusesOtherCounts) {
    for (int bad : {0, 2, 3, 16, -4}) {
        try {
            make(16, 16, bad);
            FAIL() << "samples " << bad << " accepted";
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find("ContextOptions::samples = " + std::to_string(bad)), std::string::npos) << m;
            EXPECT_NE(m.find("1 (no multisampling), 4 or 8"), std::string::npos) << m;
        }
    }
    for (int good : {1, 4, 8}) EXPECT_EQ(make(16, 16, good).samples(), good);
}

TEST(Msaa, CApiFlagsPickTheSamples) {
    SmContext* c = nullptr;
    EXPECT_EQ(smCreateContext(16, 16, 1, SM_CONTEXT_MSAA_4X | SM_CONTEXT_MSAA_8X, &c), SM_INVALID_VALUE);
    EXPECT_NE(std::string(smGetErrorString()).find("SM_CONTEXT_MSAA_4X and SM_CONTEXT_MSAA_8X"), std::string::npos);
    ASSERT_EQ(smCreateContext(16, 16, 1, SM_CONTEXT_MSAA_8X, &c), SM_OK);
    smDestroyContext(c);
}

struct SharedEdge {
    const char* name;
    int samples;
    double a[2], b[2];  // the shared edge, through sample positions
};

// Two triangles share an edge that passes exactly through sample positions (every point of the
// edge on the sub-pixel grid). Drawn red and green with additive blending (One, One): each
// sample of the quad must take exactly one of them (no gap, no double blend), the very one the
// top-left rule gives it; the resolve is the mean.
class MsaaSharedEdge : public testing::TestWithParam<SharedEdge> {};

TEST_P(MsaaSharedEdge, EverySampleOnceByTheTopLeftRule) {
    const SharedEdge& e = GetParam();
    const int W = 64, S = e.samples;
    Context ctx = make(W, W, S);
    ctx.bind(test::pass_vertex_shader());
    // clang-format off
    SmShader flat = SmBeginShader(1, "msaa_flat"); {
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
    ctx.bind(flat);
    ctx.blend(true);
    ctx.blend_func(pipeline::BlendFactor::One, pipeline::BlendFactor::One);
    ctx.clear(true, true);
    // The quad's other corners: either side of the edge, far enough to hold whole pixels around it.
    const double mx = 0.5 * (e.a[0] + e.b[0]), my = 0.5 * (e.a[1] + e.b[1]);
    const double nx = -(e.b[1] - e.a[1]), ny = e.b[0] - e.a[0];
    const double len = std::hypot(nx, ny), k = 12 / len;
    double t1[3][2] = {{e.a[0], e.a[1]}, {e.b[0], e.b[1]}, {std::round(mx + k * nx), std::round(my + k * ny)}};
    double t2[3][2] = {{e.a[0], e.a[1]}, {e.b[0], e.b[1]}, {std::round(mx - k * nx), std::round(my - k * ny)}};
    const auto tri = [&](const double(*v)[2], float u, float w) {
        test::draw(ctx,
                   {at_window(v[0][0], v[0][1], 0, u, w, 0, 0, W, W), at_window(v[1][0], v[1][1], 0, u, w, 0, 0, W, W),
                    at_window(v[2][0], v[2][1], 0, u, w, 0, 0, W, W)});
    };
    tri(t1, 1, 0);  // red
    tri(t2, 0, 1);  // green
    std::vector<float> rgba(4 * W * W);
    ctx.read_color(rgba.data());
    ccw(t1), ccw(t2);
    const std::vector<Sample> pos = positions(S);
    int on_edge = 0, split = 0;
    for (int y = 0; y < W; ++y)
        for (int x = 0; x < W; ++x) {
            int n1 = 0, n2 = 0;
            for (const Sample& p : pos) {
                const double sx = x + p.x, sy = y + p.y;
                n1 += inside(t1, sx, sy), n2 += inside(t2, sx, sy);
                // A sample exactly on the shared edge (the cross product is exact on the grid).
                on_edge += (e.b[0] - e.a[0]) * (sy - e.a[1]) == (e.b[1] - e.a[1]) * (sx - e.a[0]) &&
                           sx >= std::min(e.a[0], e.b[0]) && sx <= std::max(e.a[0], e.b[0]) &&
                           sy >= std::min(e.a[1], e.b[1]) && sy <= std::max(e.a[1], e.b[1]);
            }
            ASSERT_LE(n1 + n2, S) << "the two triangles overlap at a sample of pixel (" << x << ", " << y << ")";
            const float* c = &rgba[4 * (size_t(y) * W + x)];
            EXPECT_EQ(c[0], float(n1) / S) << e.name << " red at (" << x << ", " << y << ")";
            EXPECT_EQ(c[1], float(n2) / S) << e.name << " green at (" << x << ", " << y << ")";
            EXPECT_EQ(c[3], float(n1 + n2) / S) << e.name << " alpha at (" << x << ", " << y << ")";
            split += n1 > 0 && n2 > 0 && n1 + n2 == S;
        }
    // The edge is the case in point: it goes through samples, and pixels are shared along it.
    EXPECT_GT(on_edge, 8) << e.name;
    EXPECT_GT(split, 8) << e.name;
}

INSTANTIATE_TEST_SUITE_P(Edges, MsaaSharedEdge,
                         testing::Values(
                             // 4x sample 2 is (0.125, 0.375) from the lower-left corner; (2, -1) steps keep it there.
                             SharedEdge{"4x_slope", 4, {8.125, 40.375}, {48.125, 20.375}},
                             // 4x sample 0 is at x = 0.375: a vertical edge through a column's samples, and the
                             // same edge drawn the other way (top-left: the left edge's samples).
                             SharedEdge{"4x_vertical", 4, {20.375, 6}, {20.375, 58}},
                             SharedEdge{"4x_vertical_down", 4, {20.375, 58}, {20.375, 6}},
                             // 4x sample 1 is at y = 0.625: a horizontal edge (top edges own their samples).
                             SharedEdge{"4x_horizontal", 4, {6, 30.625}, {58, 30.625}},
                             // 8x: sample 0 at x = 0.5625, sample 5 at (0.0625, 0.5625).
                             SharedEdge{"8x_vertical", 8, {33.5625, 6}, {33.5625, 58}},
                             SharedEdge{"8x_diagonal", 8, {10.0625, 10.5625}, {50.0625, 50.5625}}),
                         [](const testing::TestParamInfo<SharedEdge>& i) { return std::string(i.param.name); });

// Where a pixel's centre lies outside the triangle but samples are inside, the fragment is
// shaded at the centroid of those samples: an attribute 0 on an edge and positive inside stays
// >= 0 there (at the centre it would be extrapolated below 0), and sqrt of it stays a number.
TEST(Msaa, CentroidKeepsAttributesInsideTheTriangle) {
    const int W = 64;
    // clang-format off
    SmShader root = SmBeginShader(1, "msaa_sqrt_u"); {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor4f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        c = SmColor4f(t.x(), sqrt(t.x()), t.y(), 1);  // NaN for a u below 0
        oz = z;
        oxy = xy;
    } SmEndShader();
    // clang-format on
    std::vector<std::vector<float>> frames;
    for (int samples : {1, 4, 8}) {
        Context ctx = make(W, W, samples);
        ctx.bind(test::pass_vertex_shader());
        ctx.bind(root);
        ctx.clear(true, true);
        // u = 0 along the long sloped edge (a, b), 1 at c; v = 1 - u. Vertices on the 1/256 grid,
        // so snapping moves nothing and the planes are exact.
        test::draw(ctx, {at_window(3.25, 5.5, 0, 0, 1, 0, 0, W, W), at_window(60.75, 37.125, 0, 0, 1, 0, 0, W, W),
                         at_window(8.5, 60.25, 0, 1, 0, 0, 0, W, W)});
        frames.emplace_back(4 * W * W);
        ctx.read_color(frames.back().data());
    }
    for (size_t f = 1; f < frames.size(); ++f) {
        int centroid_pixels = 0;
        for (int i = 0; i < W * W; ++i) {
            const float* c = &frames[f][4 * size_t(i)];
            ASSERT_TRUE(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]))
                << "pixel (" << i % W << ", " << i / W << ") at " << (f == 1 ? 4 : 8) << "x";
            // The resolved u is the fragment's u times the covered fraction: in [0, alpha].
            EXPECT_GE(c[0], 0.0f) << "pixel (" << i % W << ", " << i / W << ")";
            EXPECT_LE(c[0], c[3] * 1.000001f) << "pixel (" << i % W << ", " << i / W << ")";
            centroid_pixels += c[3] > 0 && frames[0][4 * size_t(i) + 3] == 0;  // no centre: a centroid
        }
        EXPECT_GT(centroid_pixels, 20) << "pixels shaded at a centroid";
    }
}

// Each fragment sharing a pixel is shaded at the centroid of its samples, so the fragments' shading
// points average to the pixel centre: for an attribute linear over the screen and continuous
// across the triangles' shared edge, every pixel of the quad resolves to its value at the centre
// (shading one of them at the centre and the other at its centroid would not).
TEST(Msaa, FragmentsSharingAPixelAverageToItsCentre) {
    const int W = 64;
    for (int samples : {4, 8}) {
        Context ctx = make(W, W, samples);
        ctx.bind(test::pass_vertex_shader());
        ctx.bind(test::uv_fragment_shader());
        ctx.clear(true, true);
        const double q[4][2] = {{8.3, 8.1}, {55.7, 8.9}, {55.2, 56.3}, {8.6, 55.4}};
        const auto v = [&](int k) { return at_window(q[k][0], q[k][1], 0, float(q[k][0] / W), 0, 0, 0, W, W); };
        test::draw(ctx, {v(0), v(1), v(2), v(0), v(2), v(3)});
        std::vector<float> rgba(4 * W * W);
        ctx.read_color(rgba.data());
        int whole = 0;
        for (int y = 0; y < W; ++y)
            for (int x = 0; x < W; ++x) {
                const float* c = &rgba[4 * (size_t(y) * W + x)];
                if (c[3] != 1) continue;
                ++whole;
                EXPECT_NEAR(c[0], (x + 0.5) / W, 2e-6) << samples << "x pixel (" << x << ", " << y << ")";
            }
        EXPECT_GT(whole, 2000);
    }
}

// A pixel whose samples are all covered is shaded at its centre as without multisampling, and
// the resolve of equal samples is exact: a big triangle's inner pixels are the 1-sample bits.
// The Z channel is the nearest sample: a partly covered pixel over the cleared 1 reads the
// triangle's depth there.
TEST(Msaa, CoveredPixelsKeepTheSingleSampleBitsAndDepthIsTheNearestSample) {
    const int W = 96;
    std::vector<std::vector<float>> color, depth;
    for (int samples : {1, 4, 8}) {
        Context ctx = make(W, W, samples, 2);
        ctx.bind(test::pass_vertex_shader());
        ctx.bind(test::uv_fragment_shader());
        ctx.depth_test(true);
        ctx.clear(true, true);
        test::draw(ctx, {at_window(2.3, 3.1, 0.5, 0, 0, 0, 0, W, W), at_window(93.7, 10.9, -0.25, 1, 0, 0, 0, W, W),
                         at_window(30.2, 91.6, 0.75, 0, 1, 0, 0, W, W)});
        color.emplace_back(4 * W * W), depth.emplace_back(W * W);
        ctx.read_color(color.back().data());
        ctx.read_depth(depth.back().data());
    }
    for (size_t f = 1; f < color.size(); ++f) {
        int whole = 0, partial = 0;
        for (int i = 0; i < W * W; ++i) {
            const float a = color[f][4 * size_t(i) + 3];
            if (a == 1 && color[0][4 * size_t(i) + 3] == 1) {
                ++whole;
                for (int ch = 0; ch < 3; ++ch)
                    ASSERT_EQ(std::bit_cast<uint32_t>(color[f][4 * size_t(i) + ch]),
                              std::bit_cast<uint32_t>(color[0][4 * size_t(i) + ch]))
                        << "pixel (" << i % W << ", " << i / W << ") channel " << ch;
            } else if (a > 0 && a < 1) {
                ++partial;
                EXPECT_LT(depth[f][size_t(i)], 1.0f) << "pixel (" << i % W << ", " << i / W << ")";
            } else if (a == 0) {
                EXPECT_EQ(depth[f][size_t(i)], 1.0f);
            }
        }
        EXPECT_GT(whole, 2000);
        EXPECT_GT(partial, 100);
    }
}

// Same scene, same bits, for 1 and 2 threads (and tiles of 16 pixels, so that many triangles
// straddle tiles), with depth test, overlapping triangles, and with blending; and without the
// overdraw skip (per sample: a fragment whose samples later ones all take is not shaded).
TEST(Msaa, FramesAreBitIdenticalForOneAndTwoThreads) {
    for (int samples : {4, 8})
        for (bool blend : {false, true}) {
            std::vector<std::vector<float>> color, depth;
            uint64_t overdrawn = 0;
            for (int run : {0, 1, 2}) {
                const int threads = run == 0 ? 1 : 2;
                ContextOptions o;
                o.width = 80, o.height = 72, o.threads = threads, o.samples = samples, o.tile_size = 16;
                o.skip_overdraw = run != 2;
                Context ctx(o);
                ctx.bind(test::pass_vertex_shader());
                ctx.bind(test::uv_fragment_shader());
                ctx.depth_test(!blend);
                ctx.blend(blend);
                ctx.blend_func(pipeline::BlendFactor::One, pipeline::BlendFactor::OneMinusSrcAlpha);
                ctx.clear(true, true);
                std::vector<V> tris;
                uint32_t r = 12345;
                const auto next = [&] { return (r = r * 1664525u + 1013904223u) >> 8 & 0xffff; };
                for (int t = 0; t < 60; ++t)
                    for (int k = 0; k < 3; ++k)
                        tris.push_back(at_window(next() % 8000 / 100.0, next() % 7200 / 100.0,
                                                 next() % 1000 / 1000.0 - 0.5, float(next() % 100) / 100,
                                                 float(next() % 100) / 100, 0, 0, 80, 72));
                test::draw(ctx, tris);
                if (run == 1) overdrawn = ctx.stats().fragments_overdrawn;
                color.push_back(test::copy_of(ctx.framebuffer().color()));
                depth.push_back(test::copy_of(ctx.framebuffer().depth()));
            }
            for (int run : {1, 2}) {
                EXPECT_TRUE(test::same_bits(color[0], color[size_t(run)]))
                    << samples << "x blend " << blend << " run " << run;
                EXPECT_TRUE(test::same_bits(depth[0], depth[size_t(run)]))
                    << samples << "x blend " << blend << " run " << run;
            }
            if (!blend) {
                EXPECT_GT(overdrawn, 0u) << samples << "x: the overdraw skip took part";
            }
        }
}

// The hidden-triangle skip (ContextOptions::skip_hidden) under MSAA tests the depth of every
// sample of a triangle's box against a bound of its depth at every sample position: a triangle
// behind a near quad at every pixel centre of its box but in front of it at the samples left of
// its first column's centres is drawn there (a bound over the centres alone would skip it), one
// behind the quad at every sample is skipped, and the frames equal those without the skip.
TEST(Msaa, HiddenTriangleSkipTestsEverySample) {
    for (int samples : {4, 8}) {
        std::vector<std::vector<float>> color, depth;
        uint64_t hidden = 0;
        for (bool skip : {true, false}) {
            ContextOptions o;
            o.width = 64, o.height = 64, o.threads = 1, o.samples = samples;
            o.skip_hidden = skip;
            Context ctx(o);
            ctx.bind(test::pass_vertex_shader());
            ctx.bind(test::uv_fragment_shader());
            ctx.depth_test(true);
            ctx.clear(true, true);
            // Window depth 0.5 everywhere, then a slope in x through depth 0.5 at x = 10.45 (its
            // left edge at 10.1: column 10's samples at x < 10.45 are nearer than the quad), then
            // a triangle behind the quad everywhere.
            const auto z = [](double x) { return 0.01 * (x - 10.45); };
            const std::vector<V> tris = {at_window(0, 0, 0, 0.2f, 0.2f),           at_window(64, 0, 0, 0.2f, 0.2f),
                                         at_window(64, 64, 0, 0.2f, 0.2f),         at_window(0, 0, 0, 0.2f, 0.2f),
                                         at_window(64, 64, 0, 0.2f, 0.2f),         at_window(0, 64, 0, 0.2f, 0.2f),
                                         at_window(10.1, 10, z(10.1), 0.9f, 0.1f), at_window(30, 10, z(30), 0.9f, 0.1f),
                                         at_window(10.1, 30, z(10.1), 0.9f, 0.1f), at_window(40, 40, 0.5, 0.1f, 0.9f),
                                         at_window(60, 40, 0.5, 0.1f, 0.9f),       at_window(50, 60, 0.5, 0.1f, 0.9f)};
            test::draw(ctx, tris);
            if (skip) hidden = ctx.stats().triangles_hidden;
            color.push_back(test::copy_of(ctx.framebuffer().color()));
            depth.push_back(test::copy_of(ctx.framebuffer().depth()));
        }
        EXPECT_TRUE(test::same_bits(color[0], color[1])) << samples << "x";
        EXPECT_TRUE(test::same_bits(depth[0], depth[1])) << samples << "x";
        EXPECT_EQ(hidden, 1u) << samples << "x: only the triangle behind the quad at every sample is skipped";
        // The sloped triangle shows in column 10 (its colour mixed into the resolve) and not in
        // column 12, where the quad is nearer at every sample.
        const float* c = color[0].data();
        EXPECT_NE(c[4 * (20 * 64 + 10)], 0.2f) << samples << "x";
        EXPECT_EQ(c[4 * (20 * 64 + 12)], 0.2f) << samples << "x";
    }
}

}  // namespace
}  // namespace smash

namespace smash {
namespace {

// A clear of a scissor rectangle with a colour mask, between two draws (tiles of 16 pixels, the
// first draw's written back from the threads' buffers): every sample of the rectangle takes the
// masked channels, the second draw (into tiles that now hold samples) covers
// its samples over them, and each pixel resolves to the mean of its samples. The expected value
// of each sample comes from the coverage rule (inside(), positions()) and the draws' constant
// colours, its pixel's mean in the resolve's order of sums: the same bits. 4 and 8 samples.
TEST(Msaa, ScissoredMaskedClearBetweenDrawsReachesEverySample) {
    const int W = 40, H = 24;
    const float back[4] = {0.1f, 0.2f, 0.3f, 0.4f}, mask_clear = 0.9f;
    const int rx = 5, ry = 3, rw = 30, rh = 12;  // into a tile the first draw leaves pending
    // Constant texture coordinates: colour (u, v, the checker of (u, v), 1) over each triangle.
    double t1[3][2] = {{2.5, 1.25}, {31.75, 6.5}, {9.25, 21.75}},
           t2[3][2] = {{14.5, 4.75}, {37.25, 19.5}, {3.75, 16.25}};
    const float c1[4] = {0.25f, 0.5f, 0, 1}, c2[4] = {0.75f, 0.125f, 1, 1};
    for (int samples : {4, 8}) {
        ContextOptions o;
        o.width = W, o.height = H, o.threads = 2, o.samples = samples, o.tile_size = 16;
        Context ctx(o);
        ctx.bind(test::pass_vertex_shader());
        ctx.bind(test::uv_fragment_shader());
        // Colour and depth both cleared to new values: the first draw's tiles are drawn in the
        // threads' buffers and written back; the rectangle's and the second draw's in the
        // framebuffer's samples, or again in a buffer where the tile was still pending.
        ctx.clear_color(back[0], back[1], back[2], back[3]);
        ctx.clear_depth(0.5f);
        ctx.clear(true, true);
        const auto tri = [&](const double(*v)[2], const float* c) {
            std::vector<V> t;
            for (int k = 0; k < 3; ++k) t.push_back(at_window(v[k][0], v[k][1], 0, c[0], c[1], 0, 0, W, H));
            test::draw(ctx, t);
        };
        tri(t1, c1);
        ctx.scissor_test(true);
        ctx.scissor(rx, ry, rw, rh);
        ctx.color_mask(true, false, true, false);
        ctx.clear_color(mask_clear, mask_clear, mask_clear, mask_clear);
        ctx.clear(true, false);
        ctx.scissor_test(false);
        ctx.color_mask(true, true, true, true);
        tri(t2, c2);
        std::vector<float> got(4 * W * H);
        ctx.read_color(got.data());
        ccw(t1), ccw(t2);
        const std::vector<Sample> at = positions(samples);
        int mixed = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                float s[8][4];
                for (int k = 0; k < samples; ++k) {
                    const double px = x + at[size_t(k)].x, py = y + at[size_t(k)].y;
                    std::copy(back, back + 4, s[k]);
                    if (inside(t1, px, py)) std::copy(c1, c1 + 4, s[k]);
                    if (x >= rx && x < rx + rw && y >= ry && y < ry + rh) s[k][0] = s[k][2] = mask_clear;
                    if (inside(t2, px, py)) std::copy(c2, c2 + 4, s[k]);
                }
                for (int ch = 0; ch < 4; ++ch) {
                    const auto v = [&](int k) { return s[k][ch]; };
                    const float want =
                        samples == 4 ? ((v(0) + v(1)) + (v(2) + v(3))) * 0.25f
                                     : (((v(0) + v(1)) + (v(2) + v(3))) + ((v(4) + v(5)) + (v(6) + v(7)))) * 0.125f;
                    ASSERT_EQ(std::bit_cast<uint32_t>(got[4 * size_t(y * W + x) + size_t(ch)]),
                              std::bit_cast<uint32_t>(want))
                        << samples << " samples, pixel (" << x << ", " << y << ") channel " << ch;
                }
                bool same = true;
                for (int k = 1; k < samples; ++k) same &= std::equal(s[k], s[k] + 4, s[0]);
                mixed += !same;
            }
        EXPECT_GT(mixed, 40) << "pixels whose samples differ";
    }
}

}  // namespace
}  // namespace smash
