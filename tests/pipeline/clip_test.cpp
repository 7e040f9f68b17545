// Homogeneous clipping: triangles crossing the near plane and w = 0, and docs/precision.md case 16
// (w = 1e-30, w = 0, |x| >= 3.4e34, NaN and infinite positions): no crash, no NaN, right pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline_helpers.hpp"

using namespace smash;
using namespace smash::test;

namespace {

constexpr int W = 96, H = 64;
const glm::mat4 proj = glm::perspective(glm::radians(60.0f), float(W) / H, 0.1f, 10.0f);

// A view-space point on the plane y = -0.5 with texture coordinate u = (x + 3) / 6, v = (1 - z) / 7.
V on_plane(float x, float z) {
    const glm::vec4 p = proj * glm::vec4(x, -0.5f, z, 1.0f);
    return {(x + 3) / 6, (1 - z) / 7, p.x, p.y, p.z, p.w};
}

struct Clip : ::testing::Test {
    void SetUp() override {
        SmBindShader(pass_vertex_shader());
        SmBindShader(uv_fragment_shader());
    }
};

// Every covered pixel has finite colour channels within [lo, hi].
size_t check_finite(pipeline::Context& ctx, float lo, float hi) {
    size_t covered = 0;
    const auto& c = ctx.framebuffer().color();
    for (size_t i = 0; i < c.size(); i += 4) {
        if (c[i + 3] == 0) continue;
        ++covered;
        for (int k = 0; k < 2; ++k) {
            EXPECT_TRUE(std::isfinite(c[i + k])) << "pixel " << i / 4;
            EXPECT_GE(c[i + k], lo - 1e-5f);
            EXPECT_LE(c[i + k], hi + 1e-5f);
        }
    }
    return covered;
}

}  // namespace

TEST_F(Clip, TriangleThroughTheNearPlaneKeepsItsPerspectiveCorrectTexcoords) {
    auto ctx = make_context(W, H, 1, 32);
    // Two vertices behind the eye (z = +1, so w = -1), one far in front.
    const V a = on_plane(-3, 1), b = on_plane(3, 1), c = on_plane(0, -6);
    ASSERT_LT(a.w, 0);
    ASSERT_GT(c.w, 0);
    draw(ctx, {a, b, c});
    EXPECT_EQ(ctx.stats().triangles_clipped, 1u);
    EXPECT_GE(ctx.stats().triangles_from_clipping, 1u);
    const auto& fb = ctx.framebuffer();
    const double t = std::tan(glm::radians(30.0)), aspect = double(W) / H;
    size_t covered = 0;
    double worst = 0;
    for (int py = 0; py < H; ++py)
        for (int px = 0; px < W; ++px) {
            const float* rgba = fb.color(px, py);
            if (rgba[3] == 0) continue;
            ++covered;
            ASSERT_TRUE(std::isfinite(rgba[0]) && std::isfinite(rgba[1]));
            const double xn = (px + 0.5) / W * 2 - 1, yn = (py + 0.5) / H * 2 - 1;
            ASSERT_LT(yn, 0) << "covered above the horizon";
            const double s = -0.5 / (yn * t), x = s * xn * t * aspect, z = -s;
            worst = std::max({worst, std::abs(rgba[0] - (x + 3) / 6), std::abs(rgba[1] - (1 - z) / 7)});
        }
    EXPECT_GT(covered, 1000u);
    EXPECT_LT(worst, 2e-3);
}

TEST_F(Clip, TrianglesBehindTheEyeOrAtWZeroDrawNothing) {
    auto ctx = make_context(W, H);
    draw(ctx, {on_plane(-3, 1), on_plane(3, 1), on_plane(0, 2)});             // all w < 0
    draw(ctx, {{0, 0, 0, 0, 0, 0}, {0, 0, 1, 0, 0, 0}, {0, 0, 0, 1, 0, 0}});  // all w = 0
    EXPECT_EQ(ctx.stats().fragments_covered, 0u);
    EXPECT_EQ(check_finite(ctx, 0, 1), 0u);
}

// docs/precision.md case 16.
TEST_F(Clip, DegenerateHomogeneousPositionsNeitherCrashNorMakeNaN) {
    auto ctx = make_context(W, H, 2, 16);
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const V a{0, 0, -0.5f, -0.5f, 0, 1}, b{1, 0, 0.5f, -0.5f, 0, 1};
    const V odd[] = {
        {0.5f, 1, 0, 0.5f, 0, 1e-30f},   // w = 1e-30: x/w, y/w far beyond the guard band
        {0.5f, 1, 0.3f, 0.2f, 0, 0},     // w = 0
        {0.5f, 1, 3.4e34f, 0.5f, 0, 1},  // |x| >= 3.4e34
        {0.5f, 1, -3.4e38f, 0.5f, 0.5f, 1},   {0.5f, 1, 0.5f, 0.5f, 0, -1e-30f},  // w just below 0
        {0.5f, 1, 1e-30f, 1e-30f, 0, 1e-30f},
    };
    for (const V& c : odd) {
        ctx.clear(true, true);
        ctx.reset_stats();
        draw(ctx, {a, b, c});
        draw(ctx, {a, c, b});
        check_finite(ctx, 0, 1);
        EXPECT_EQ(ctx.stats().triangles_nonfinite, 0u);
    }
    const V bad[] = {{0.5f, 1, nan, 0.5f, 0, 1},
                     {0.5f, 1, 0, 0.5f, 0, nan},
                     {0.5f, 1, inf, 0.5f, 0, 1},
                     {0.5f, 1, 0, 0.5f, -inf, 1}};
    for (const V& c : bad) {
        ctx.clear(true, true);
        ctx.reset_stats();
        draw(ctx, {a, b, c});
        EXPECT_EQ(ctx.stats().triangles_nonfinite, 1u);
        EXPECT_EQ(ctx.stats().fragments_covered, 0u);
    }
}

TEST_F(Clip, FarPlaneAndGuardBandClippingKeepSharedEdgesWatertight) {
    auto ctx = make_context(W, H, 1, 16);
    // A fan of triangles around the eye's axis on the plane y = -0.5, reaching past the far
    // plane (z = -10) and far outside the view: the pieces that remain tile their region.
    std::vector<V> verts;
    const V centre = on_plane(0, -2);
    const int n = 16;
    for (int k = 0; k < n; ++k) {
        const double a0 = 2 * 3.14159265358979 * k / n, a1 = 2 * 3.14159265358979 * (k + 1) / n;
        verts.push_back(centre);
        verts.push_back(on_plane(float(40 * std::cos(a0)), float(-2 + 40 * std::sin(a0))));
        verts.push_back(on_plane(float(40 * std::cos(a1)), float(-2 + 40 * std::sin(a1))));
    }
    draw(ctx, verts);
    EXPECT_GT(ctx.stats().triangles_clipped, 0u);
    const std::vector<uint8_t> got = coverage(ctx);
    const size_t covered = size_t(std::count(got.begin(), got.end(), uint8_t(1)));
    EXPECT_GT(covered, 500u);
    EXPECT_EQ(ctx.stats().fragments_covered, covered) << "a pixel covered twice along a clipped edge";
}

// A triangle reaching far past the guard band (a vertex some 10^5 viewports away): it is clipped
// against the guard band in homogeneous space, so its edges keep their directions (clamping the
// far vertex's window coordinates instead would turn them): it covers exactly the pixels whose
// centres the exact triangle holds, but for those within 1/100 pixel of an edge (snapping's say).
TEST_F(Clip, TrianglePastTheGuardBandKeepsItsEdges) {
    auto ctx = make_context(W, H, 1, 16);
    const V a{0, 0, -0.5f, -0.5f, 0.5f, 1}, b{0, 0, 0.5f, -0.5f, 0.5f, 1}, c{0, 0, 3e4f, 1e5f, 0.5f, 1};
    draw(ctx, {a, b, c, a, a, a, b, b, b});  // vertices 4 at a time and one by one: both paths
    EXPECT_EQ(ctx.stats().triangles_clipped, 1u);
    const std::vector<uint8_t> got = coverage(ctx);
    const auto window = [](const V& v) {
        return std::array<double, 2>{(double(v.x) / v.w + 1) * W / 2, (double(v.y) / v.w + 1) * H / 2};
    };
    const std::array<double, 2> p[3] = {window(a), window(b), window(c)};
    size_t inside = 0, checked = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double nearest = 1e30;  // signed distance to the nearest edge, positive inside
            for (int i = 0; i < 3; ++i) {
                const auto& s = p[i];
                const auto& e = p[(i + 1) % 3];
                const double dx = e[0] - s[0], dy = e[1] - s[1];
                nearest = std::min(nearest, (dx * (y + 0.5 - s[1]) - dy * (x + 0.5 - s[0])) / std::hypot(dx, dy));
            }
            if (std::fabs(nearest) < 0.01) continue;
            ++checked;
            inside += nearest > 0;
            EXPECT_EQ(got[size_t(y) * W + x], nearest > 0 ? 1 : 0) << "pixel " << x << ", " << y;
        }
    EXPECT_GT(inside, 1000u);
    EXPECT_GT(checked, size_t(W * H) - 200);
}
