// Perspective-correct (ratiolinear) interpolation: a texture-coordinate checker on a plane seen at
// a grazing angle (w from 0.15 to 4), against the analytic answer and a double-precision reference.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline_helpers.hpp"

using namespace smash;
using namespace smash::test;

namespace {

constexpr int W = 128, H = 128;
constexpr double z_near = 0.15, z_far = 4.0;

struct PlaneScene {
    glm::mat4 proj = glm::perspective(glm::radians(60.0f), 1.0f, 0.1f, 10.0f);
    // The quad y = -0.5, x in [-1, 1], z in [-4, -0.15]; u = (x + 1) / 2, v = (-z - 0.15) / 3.85.
    V vertex(double u, double v) const {
        const glm::vec4 p = proj * glm::vec4(float(2 * u - 1), -0.5f, float(-(z_near + (z_far - z_near) * v)), 1.0f);
        return {float(u), float(v), p.x, p.y, p.z, p.w};
    }
    // The texture coordinate where pixel centre (px, py)'s ray meets the plane.
    bool analytic(int px, int py, double& u, double& v) const {
        const double t = std::tan(glm::radians(30.0));
        const double xn = (px + 0.5) / W * 2 - 1, yn = (py + 0.5) / H * 2 - 1;
        if (yn >= 0) return false;
        const double s = -0.5 / (yn * t);  // distance along -z
        const double x = s * xn * t, z = -s;
        u = (x + 1) / 2, v = (-z - z_near) / (z_far - z_near);
        return true;
    }
};

// The rasterizer's window coordinates, replicated: in float, before they are snapped to 1/256
// pixel for coverage (interpolation uses them unsnapped).
void window(const V& p, double& x, double& y, double& oow) {
    const float w = 1.0f / p.w;
    x = double(p.x * w * 64.0f + 64.0f);
    y = double(p.y * w * 64.0f + 64.0f);
    oow = 1.0 / double(p.w);
}

}  // namespace

TEST(Interpolation, TexcoordCheckerIsPerspectiveCorrect) {
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    auto ctx = make_context(W, H, 1, 32);
    PlaneScene s;
    const V a = s.vertex(0, 0), b = s.vertex(1, 0), c = s.vertex(1, 1), d = s.vertex(0, 1);
    ASSERT_NEAR(a.w, z_near, 1e-6);
    ASSERT_NEAR(c.w, z_far, 1e-6);
    draw(ctx, {a, b, c, a, c, d});
    const auto& fb = ctx.framebuffer();

    // Reference: the same triangles, barycentrics and 1/w weights in double; a pixel belongs to
    // the triangle it is deepest inside (snapping moves edges by up to 1/512 pixel).
    const V tris[2][3] = {{a, b, c}, {a, c, d}};
    double worst_exact = 0, worst_analytic = 0, worst_affine = 0;
    int pixels = 0, checker_checked = 0;
    for (int py = 0; py < H; ++py)
        for (int px = 0; px < W; ++px) {
            const float* rgba = fb.color(px, py);
            if (rgba[3] == 0) continue;
            ++pixels;
            const double sx = px + 0.5, sy = py + 0.5;
            double ref_u = -1, ref_v = -1, aff_u = -1, deepest = -1;
            for (const auto& t : tris) {
                double x[3], y[3], q[3];
                for (int k = 0; k < 3; ++k) window(t[k], x[k], y[k], q[k]);
                const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
                double l[3];
                for (int k = 0; k < 3; ++k) {
                    const int i = (k + 1) % 3, j = (k + 2) % 3;
                    l[k] = ((x[j] - x[i]) * (sy - y[i]) - (y[j] - y[i]) * (sx - x[i])) / area;
                }
                const double depth = std::min({l[0], l[1], l[2]});
                if (depth < deepest) continue;
                deepest = depth;
                const double den = l[0] * q[0] + l[1] * q[1] + l[2] * q[2];
                ref_u = (l[0] * q[0] * t[0].u + l[1] * q[1] * t[1].u + l[2] * q[2] * t[2].u) / den;
                ref_v = (l[0] * q[0] * t[0].v + l[1] * q[1] * t[1].v + l[2] * q[2] * t[2].v) / den;
                aff_u = l[0] * t[0].u + l[1] * t[1].u + l[2] * t[2].u;
            }
            ASSERT_GE(deepest, -0.01) << "pixel (" << px << ", " << py << ") covered outside both triangles";
            worst_exact = std::max({worst_exact, std::abs(rgba[0] - ref_u), std::abs(rgba[1] - ref_v)});
            worst_affine = std::max(worst_affine, std::abs(aff_u - ref_u));
            double u, v;
            ASSERT_TRUE(s.analytic(px, py, u, v));
            worst_analytic = std::max({worst_analytic, std::abs(rgba[0] - u), std::abs(rgba[1] - v)});
            // The shader's checker against the analytic one, away from the lines.
            const double fu = u * 8 - std::floor(u * 8), fv = v * 8 - std::floor(v * 8);
            const double margin = 0.02;
            if (fu > margin && fu < 1 - margin && fv > margin && fv < 1 - margin) {
                const int want = (int(std::floor(u * 8)) + int(std::floor(v * 8))) & 1;
                EXPECT_EQ(rgba[2], float(want)) << "checker at (" << px << ", " << py << ")";
                ++checker_checked;
            }
        }
    EXPECT_GT(pixels, 4000);
    EXPECT_GT(checker_checked, 3000);
    EXPECT_LT(worst_exact, 2e-5) << "against the double-precision reference on the same triangles";
    EXPECT_LT(worst_analytic, 2e-4) << "against the ray-plane intersection";
    EXPECT_GT(worst_affine, 0.05) << "the scene must tell perspective-correct from affine interpolation";
}

TEST(Interpolation, DepthIsLinearInScreenSpace) {
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    auto ctx = make_context(64, 64);
    ctx.depth_test(true);
    ctx.depth_func(pipeline::DepthFunc::Always);
    ctx.depth_range(0.25f, 0.75f);
    // z_ndc = -0.5 .. 0.5 across x: window depth 0.375 .. 0.625 (depth range [0.25, 0.75]).
    draw(ctx, {at_window(0, 0, -0.5), at_window(64, 0, 0.5), at_window(64, 64, 0.5), at_window(0, 0, -0.5),
               at_window(64, 64, 0.5), at_window(0, 64, -0.5)});
    const auto& fb = ctx.framebuffer();
    for (int y = 0; y < 64; y += 7)
        for (int x = 0; x < 64; ++x) {
            const double want = 0.5 + 0.25 * (-0.5 + (x + 0.5) / 64);  // z_ndc * (f - n) / 2 + (n + f) / 2
            ASSERT_NEAR(*fb.depth(x, y), want, 1e-6) << x << ", " << y;
        }
}
