// Numerical-stability stress tests through the whole pipeline (docs/precision.md's stress
// cases): each draws a small frame and asserts the documented behaviour: no NaN unless the
// input (or IEEE arithmetic on the input) makes one, no crash, no lost tile, coverage sane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline_helpers.hpp"
#include "sphere_scene.hpp"

using namespace smash;
using namespace smash::test;
using pipeline::Context;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

bool pixel_nan(const float* c) { return std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2]) || std::isnan(c[3]); }
bool pixel_finite(const float* c) {
    return std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]) && std::isfinite(c[3]);
}

struct Scan {
    size_t covered = 0, nan = 0, nonfinite = 0, nonfinite_uncovered = 0;
    std::vector<uint8_t> mask, nan_mask;
};
Scan scan(Context& ctx) {
    const auto& fb = ctx.framebuffer();
    Scan s;
    const size_t n = size_t(fb.width()) * fb.height();
    s.mask.resize(n), s.nan_mask.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const float* c = &fb.color()[4 * i];
        const bool cov = c[3] > 0, fin = pixel_finite(c) && std::isfinite(fb.depth()[i]);
        s.mask[i] = cov, s.nan_mask[i] = pixel_nan(c);
        s.covered += cov, s.nan += s.nan_mask[i], s.nonfinite += !fin, s.nonfinite_uncovered += !fin && !cov;
    }
    return s;
}
size_t mask_diff(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    size_t d = 0;
    for (size_t i = 0; i < a.size(); ++i) d += a[i] != b[i];
    return d;
}
// One draw's tiles are all either visited or counted empty.
void expect_tiles_accounted(Context& ctx, uint64_t draws = 1) {
    const auto& st = ctx.stats();
    EXPECT_EQ(st.tiles_visited + st.tiles_empty, draws * uint64_t(ctx.framebuffer().tiles()));
}

// ---- An independent inside test: vertices snapped to 1/256 px, pixel centres classified by their
// signed distance to each edge; within `eps` of an edge a centre is ambiguous (top-left rule,
// float round trip of the window coordinate).
struct Tri {
    double x[3], y[3];
};
double snap(double v) { return std::nearbyint(v * 256) / 256; }
Tri snapped(Tri t) {
    for (int i = 0; i < 3; ++i) t.x[i] = snap(t.x[i]), t.y[i] = snap(t.y[i]);
    return t;
}
int classify(const Tri& t, double px, double py, double eps) {  // 1 in, 0 out, -1 ambiguous
    const double area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.y[1] - t.y[0]) * (t.x[2] - t.x[0]);
    if (area == 0) return 0;
    const double s = area > 0 ? 1 : -1;
    bool amb = false;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const double ex = t.x[j] - t.x[i], ey = t.y[j] - t.y[i];
        const double d = s * (ex * (py - t.y[i]) - ey * (px - t.x[i])) / std::hypot(ex, ey);
        if (d < -eps) return 0;
        if (d <= eps) amb = true;
    }
    return amb ? -1 : 1;
}
struct RefCount {
    size_t inside = 0, ambiguous = 0, mismatches = 0, smash = 0;
};
// Compares the frame's coverage with the reference for non-overlapping triangles.
RefCount compare_coverage(Context& ctx, const std::vector<Tri>& tris, double eps) {
    const Scan s = scan(ctx);
    const int w = ctx.width(), h = ctx.height();
    std::vector<int> ref(size_t(w) * h, 0);
    for (const Tri& t0 : tris) {
        const Tri t = snapped(t0);
        const double lo_x = std::max(0.0, std::min({t.x[0], t.x[1], t.x[2]}) - 1),
                     hi_x = std::min(double(w), std::max({t.x[0], t.x[1], t.x[2]}) + 1),
                     lo_y = std::max(0.0, std::min({t.y[0], t.y[1], t.y[2]}) - 1),
                     hi_y = std::min(double(h), std::max({t.y[0], t.y[1], t.y[2]}) + 1);
        for (int y = int(lo_y); y < int(hi_y); ++y)
            for (int x = int(lo_x); x < int(hi_x); ++x) {
                const int c = classify(t, x + 0.5, y + 0.5, eps);
                int& r = ref[size_t(y) * w + x];
                if (c == 1) r = r == 0 ? 1 : r;
                if (c == -1) r = -1;
            }
    }
    RefCount rc;
    for (size_t i = 0; i < ref.size(); ++i) {
        rc.smash += s.mask[i];
        if (ref[i] == -1) {
            ++rc.ambiguous;
            continue;
        }
        rc.inside += ref[i];
        rc.mismatches += (ref[i] == 1) != (s.mask[i] != 0);
    }
    return rc;
}
std::vector<V> window_tris(const std::vector<Tri>& tris, int w, int h) {
    std::vector<V> v;
    for (const Tri& t : tris)
        for (int i = 0; i < 3; ++i) v.push_back(at_window(t.x[i], t.y[i], 0, 0.5f, 0.5f, 0, 0, w, h));
    return v;
}

// The sphere scene at 160x120 (40 stacks, 50 slices), two threads, 16-pixel tiles.
struct SphereFixture {
    examples::SphereScene scene{40, 50};
    Context ctx = make_context(160, 120, 2, 16);
    Scan render() {
        scene.bind(ctx);
        ctx.reset_stats();
        scene.frame(ctx);
        return scan(ctx);
    }
};

}  // namespace

// normalize(0) = 0 (README, docs/precision.md): zero normals give black, not NaN.
TEST(StressNormals, ZeroLengthNormalsGiveBlackNotNaN) {
    SphereFixture ref;
    const Scan r = ref.render();
    SphereFixture f;
    for (size_t k = 0; k < f.scene.mesh.vertex_count(); ++k)
        for (int c = 3; c < 6; ++c) f.scene.mesh.vertices[8 * k + c] = 0;
    const Scan s = f.render();
    std::printf("[stress] zero normals: covered %zu (unit scene %zu), NaN %zu\n", s.covered, r.covered, s.nan);
    EXPECT_GT(s.covered, 3000u);
    EXPECT_EQ(s.nan, 0u);
    EXPECT_EQ(s.nonfinite, 0u);
    EXPECT_EQ(mask_diff(s.mask, r.mask), 0u);
    expect_tiles_accounted(f.ctx);
    const auto& c = f.ctx.framebuffer().color();
    for (size_t i = 0; i < s.mask.size(); ++i)
        if (s.mask[i]) {
            ASSERT_TRUE(c[4 * i] == 0 && c[4 * i + 1] == 0 && c[4 * i + 2] == 0) << "pixel " << i;
        }
}

// Light exactly at a vertex (lvv = 0): rsq = 1/0 = inf, lvv * sqrt(inf) = 0 * inf = NaN (IEEE),
// so that vertex's irradiance is NaN and every fragment of the triangles sharing it is NaN: the
// paper's shader makes the NaN; smash confines it to those triangles. Light at a face centre: no
// vertex has lvv = 0, the frame is finite.
TEST(StressLight, LightAtTheSurfacePoint) {
    SphereFixture f;
    const int stacks = 40, slices = 50, i = stacks / 2, j = slices / 2;
    const uint32_t k = uint32_t(i * (slices + 1) + j);
    const float* pm = &f.scene.mesh.vertices[8 * k];
    f.scene.attrs.light_position = glm::vec3(pm[0], pm[1], pm[2] + -3.0f);  // modelview * pm, exactly
    const Scan s = f.render();
    expect_tiles_accounted(f.ctx);
    // The triangles sharing vertex k, drawn alone.
    std::vector<uint32_t> fan;
    const auto& idx = f.scene.mesh.indices;
    for (size_t t = 0; t < idx.size(); t += 3)
        if (idx[t] == k || idx[t + 1] == k || idx[t + 2] == k) fan.insert(fan.end(), {idx[t], idx[t + 1], idx[t + 2]});
    f.ctx.clear(true, true);
    f.ctx.draw_elements(pipeline::Primitive::Triangles, int(fan.size()), fan.data());
    const Scan fs = scan(f.ctx);
    size_t outside = 0;
    for (size_t p = 0; p < s.mask.size(); ++p) outside += s.nan_mask[p] && !fs.mask[p];
    std::printf("[stress] light at vertex: %zu fan triangles cover %zu px; NaN px %zu (outside the fan %zu), "
                "covered %zu, non-finite uncovered %zu\n",
                fan.size() / 3, fs.covered, s.nan, outside, s.covered, s.nonfinite_uncovered);
    EXPECT_EQ(outside, 0u) << "NaN spread beyond the triangles sharing the lit vertex";
    EXPECT_EQ(s.nonfinite_uncovered, 0u);
    EXPECT_LE(s.nan, fs.covered);
    EXPECT_GT(s.covered, 3000u);

    // Light at the centre of a front face (not a vertex): finite everywhere.
    SphereFixture g;
    const uint32_t a = idx[3 * 2000], b = idx[3 * 2000 + 1], c = idx[3 * 2000 + 2];
    glm::vec3 centre(0);
    for (uint32_t v : {a, b, c})
        centre += glm::vec3(g.scene.mesh.vertices[8 * v], g.scene.mesh.vertices[8 * v + 1],
                            g.scene.mesh.vertices[8 * v + 2]) /
                  3.0f;
    g.scene.attrs.light_position = centre + glm::vec3(0, 0, -3);
    const Scan gs = g.render();
    std::printf("[stress] light at a face centre: NaN %zu, non-finite %zu\n", gs.nan, gs.nonfinite);
    EXPECT_EQ(gs.nonfinite, 0u);
}

// pow's C99 special values in a fragment shader, both tiers, from attributes (possibly folded on the
// host) and from interpolated inputs (computed in the kernel).
TEST(StressPow, SpecialValuesInAFragmentShader) {
    SmAttributeParam1f pb{"stress_pow_base"}, pe{"stress_pow_exp"};
    struct Case {
        float x, y, want;
    };
    const Case cases[] = {{0, 0, 1},    {0, -1, kInf}, {-2, 3, -8}, {-2, 0.5f, kNaN},
                          {1, kInf, 1}, {kNaN, 0, 1},  {0, 40, 0},  {-2, -1, -0.5f}};
    for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
        // clang-format off
        SmShader f = SmBeginShader(1, tier == ir::Tier::Fast ? "stress_pow_fast" : "stress_pow"); {
            SmInputTexCoord2f t;  // (0, 0) at every vertex
            SmInputParam1f z;
            SmInputParam2us xy;
            SmOutputColor4f c;
            SmOutputParam1f oz;
            SmOutputParam2us oxy;
            c = SmColor4f(pow(pb, pe), pow(pb + t.x(), pe + t.y()), pow(t.x(), t.y()), 1);
            oz = z;
            oxy = xy;
        } SmEndShader();
        // clang-format on
        f.set_tier(tier);
        auto ctx = make_context(16, 16, 1, 16);
        ctx.bind(pass_vertex_shader());
        ctx.bind(f);
        const V q[4] = {{0, 0, -1, -1, 0, 1}, {0, 0, 1, -1, 0, 1}, {0, 0, 1, 1, 0, 1}, {0, 0, -1, 1, 0, 1}};
        for (const Case& k : cases) {
            pb = k.x, pe = k.y;
            ctx.clear(true, true);
            draw(ctx, {q[0], q[1], q[2], q[0], q[2], q[3]});
            const auto& fb = ctx.framebuffer();
            for (int p = 0; p < 256; ++p) {
                const float* c = fb.color(p % 16, p / 16);
                for (int ch = 0; ch < 2; ++ch) {
                    if (std::isnan(k.want))
                        ASSERT_TRUE(std::isnan(c[ch])) << "pow(" << k.x << ", " << k.y << ") ch " << ch;
                    else
                        ASSERT_EQ(c[ch], k.want)
                            << "pow(" << k.x << ", " << k.y << ") ch " << ch << " tier " << int(tier);
                }
                ASSERT_EQ(c[2], 1.0f) << "pow(0, 0) from interpolated zeros";
                ASSERT_EQ(c[3], 1.0f);
            }
        }
    }
}

// A NaN in the light colour: ec.r = NaN * rsq * ct is NaN even where ct = 0 (NaN * 0 = NaN), so
// red is NaN on every covered pixel and nowhere else; green and blue stay finite. An infinite red:
// inf where lit (ct > 0), NaN where ct = 0 (inf * 0).
TEST(StressAttributes, NaNAndInfLightColour) {
    SphereFixture f;
    f.scene.attrs.light_color = glm::vec3(kNaN, 10, 10);
    const Scan s = f.render();
    const auto& c = f.ctx.framebuffer().color();
    size_t red_nan = 0, other_bad = 0;
    for (size_t p = 0; p < s.mask.size(); ++p) {
        red_nan += std::isnan(c[4 * p]);
        other_bad += !std::isfinite(c[4 * p + 1]) || !std::isfinite(c[4 * p + 2]) || !std::isfinite(c[4 * p + 3]);
        if (!s.mask[p]) {
            ASSERT_FALSE(std::isnan(c[4 * p])) << "NaN on an uncovered pixel " << p;
        }
    }
    std::printf("[stress] NaN light red: covered %zu, red NaN %zu, other channels non-finite %zu\n", s.covered, red_nan,
                other_bad);
    EXPECT_GT(s.covered, 3000u);
    EXPECT_EQ(red_nan, s.covered);
    EXPECT_EQ(other_bad, 0u);
    expect_tiles_accounted(f.ctx);

    SphereFixture g;
    g.scene.attrs.light_color = glm::vec3(kInf, 10, 10);
    const Scan t = g.render();
    const auto& d = g.ctx.framebuffer().color();
    size_t inf = 0, nan = 0, bad = 0;
    for (size_t p = 0; p < t.mask.size(); ++p) {
        if (!t.mask[p]) {
            bad += !pixel_finite(&d[4 * p]);
            continue;
        }
        inf += std::isinf(d[4 * p]), nan += std::isnan(d[4 * p]);
        bad += !std::isfinite(d[4 * p + 1]) || !std::isfinite(d[4 * p + 2]);
    }
    std::printf("[stress] inf light red: covered %zu, red inf %zu, red NaN %zu\n", t.covered, inf, nan);
    EXPECT_EQ(bad, 0u);
    EXPECT_EQ(inf + nan, t.covered);
    EXPECT_GT(inf, 0u);
}

// A NaN texture coordinate at one vertex of one of two triangles sharing an edge: NaN on exactly
// that triangle's pixels. A NaN position drops the triangle (counted).
TEST(StressAttributes, NaNVertexInputStaysInItsTriangle) {
    auto ctx = make_context(64, 64, 2, 16);
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    const V a = at_window(4, 4, 0, 0, 0), b = at_window(60, 4, 0, 1, 0), c = at_window(60, 60, 0, 1, 1),
            d = at_window(4, 60, 0, 0, 1);
    V a_nan = a;
    a_nan.u = kNaN;
    draw(ctx, {a, b, c});
    const Scan first = scan(ctx);
    ctx.clear(true, true);
    ctx.reset_stats();
    draw(ctx, {a_nan, b, c, a, c, d});
    const Scan s = scan(ctx);
    EXPECT_EQ(s.nan_mask, first.mask);
    EXPECT_EQ(s.covered, 56u * 56u);
    expect_tiles_accounted(ctx);

    V p_nan = d;
    p_nan.x = kNaN;
    ctx.clear(true, true);
    ctx.reset_stats();
    draw(ctx, {a, b, c, a, c, p_nan});
    const Scan t = scan(ctx);
    EXPECT_EQ(ctx.stats().triangles_nonfinite, 1u);
    EXPECT_EQ(t.mask, first.mask);
    EXPECT_EQ(t.nan, 0u);
}

// Denormals are kept (no flush-to-zero, README): a light colour of 1e-40 gives the picture of
// light colour 1 scaled by 1e-40, on the denormal grid; denormal normals normalise like unit ones.
TEST(StressDenormals, DenormalLightAndNormals) {
    SphereFixture ref;
    ref.scene.attrs.light_color = glm::vec3(1, 1, 1);
    const Scan r = ref.render();
    const std::vector<float> rc = copy_of(ref.ctx.framebuffer().color());

    SphereFixture f;
    f.scene.attrs.light_color = glm::vec3(1e-40f, 1e-40f, 1e-40f);
    const Scan s = f.render();
    const auto& c = f.ctx.framebuffer().color();
    size_t denormal = 0;
    double worst = 0;  // in units of the smallest denormal
    for (size_t p = 0; p < s.mask.size(); ++p)
        for (int ch = 0; ch < 3; ++ch) {
            const float v = c[4 * p + ch];
            denormal += v != 0 && std::fpclassify(v) == FP_SUBNORMAL;
            worst = std::max(worst, std::fabs(double(v) - double(rc[4 * p + ch]) * double(1e-40f)) / 0x1p-149);
        }
    std::printf("[stress] denormal light: %zu denormal channels, worst |c - 1e-40 c_ref| = %.1f x 2^-149\n", denormal,
                worst);
    EXPECT_EQ(s.nonfinite, 0u);
    EXPECT_EQ(mask_diff(s.mask, r.mask), 0u);
    EXPECT_GT(denormal, 1000u) << "denormal results flushed";
    EXPECT_LE(worst, 64.0);

    SphereFixture g;
    g.scene.attrs.light_color = glm::vec3(1, 1, 1);
    for (size_t k = 0; k < g.scene.mesh.vertex_count(); ++k)
        for (int ch = 3; ch < 6; ++ch) g.scene.mesh.vertices[8 * k + ch] *= 1e-40f;
    const Scan t = g.render();
    const auto& d = g.ctx.framebuffer().color();
    double diff = 0, peak = 0;
    for (size_t p = 0; p < t.mask.size(); ++p)
        for (int ch = 0; ch < 3; ++ch)
            diff = std::max(diff, double(std::fabs(d[4 * p + ch] - rc[4 * p + ch]))),
            peak = std::max(peak, double(rc[4 * p + ch]));
    std::printf("[stress] denormal normals: max colour difference %.3g (peak colour %.3g)\n", diff, peak);
    EXPECT_EQ(t.nonfinite, 0u);
    EXPECT_EQ(mask_diff(t.mask, r.mask), 0u);
    EXPECT_LE(diff, 0.02 * peak);
}

// The sphere scaled by 1e6 and 1e-6 with camera, clip planes and light scaled to match (light
// colour by s^2): the same coverage as the unit scene within a few pixels, finite colours.
TEST(StressScale, SphereAtLargeAndSmallScale) {
    SphereFixture ref;
    const Scan r = ref.render();
    const std::vector<float> rc = copy_of(ref.ctx.framebuffer().color());
    for (float s : {1e6f, 1e-6f}) {
        SphereFixture f;
        for (size_t k = 0; k < f.scene.mesh.vertex_count(); ++k)
            for (int ch = 0; ch < 3; ++ch) f.scene.mesh.vertices[8 * k + ch] *= s;
        f.scene.attrs.modelview = glm::translate(glm::mat4(1), glm::vec3(0, 0, -3 * s));
        f.scene.attrs.light_position = glm::vec3(2 * s, 2 * s, 2 * s);
        f.scene.attrs.light_color = glm::vec3(10 * s * s);
        f.scene.bind(f.ctx);
        f.scene.attrs.perspective = glm::perspective(glm::radians(45.0f), 160.0f / 120.0f, 0.1f * s, 100.0f * s);
        f.ctx.reset_stats();
        f.scene.frame(f.ctx);
        const Scan t = scan(f.ctx);
        const auto& c = f.ctx.framebuffer().color();
        double diff = 0;
        for (size_t p = 0; p < t.mask.size(); ++p)
            if (t.mask[p] && r.mask[p])
                for (int ch = 0; ch < 3; ++ch) diff = std::max(diff, double(std::fabs(c[4 * p + ch] - rc[4 * p + ch])));
        const size_t md = mask_diff(t.mask, r.mask);
        std::printf("[stress] scale %g: covered %zu (unit %zu), coverage differs on %zu px, max colour diff %.3g\n",
                    double(s), t.covered, r.covered, md, diff);
        EXPECT_EQ(t.nonfinite, 0u) << s;
        EXPECT_LE(md, 8u) << s;
        EXPECT_LE(diff, 0.05) << s;
        expect_tiles_accounted(f.ctx);
    }
}

// Triangles less than a pixel wide (slivers up to 100 px tall) and triangles smaller than a pixel:
// coverage matches the independent inside test on every unambiguous pixel centre.
TEST(StressRaster, SubPixelTriangles) {
    const int w = 160, h = 120;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u01(0, 1);
    std::vector<Tri> slivers, tiny;
    for (int i = 0; i < 30; ++i) {
        const double x0 = 5 * i + 1.5 + u01(rng), y0 = 2 + 10 * u01(rng), wd = 0.05 + 0.9 * u01(rng);
        const double dx = -1 + 3 * u01(rng) * 0.5, ht = 1 + 99 * u01(rng);
        Tri t{{x0, x0 + wd, x0 + dx}, {y0, y0, y0 + ht}};
        if (i % 2) std::swap(t.x[1], t.x[2]), std::swap(t.y[1], t.y[2]);
        slivers.push_back(t);
    }
    for (int cy = 0; cy < h / 4; ++cy)
        for (int cx = 0; cx < w / 4; ++cx) {
            Tri t;
            for (int k = 0; k < 3; ++k) t.x[k] = 4 * cx + 1.2 + 0.9 * u01(rng), t.y[k] = 4 * cy + 1.2 + 0.9 * u01(rng);
            tiny.push_back(t);
        }
    for (const auto* set : {&slivers, &tiny}) {
        auto ctx = make_context(w, h, 2, 16);
        SmBindShader(pass_vertex_shader());
        SmBindShader(uv_fragment_shader());
        draw(ctx, window_tris(*set, w, h));
        const RefCount rc = compare_coverage(ctx, *set, 1e-3);
        const Scan s = scan(ctx);
        std::printf("[stress] %s: %zu triangles, reference %zu px (+%zu ambiguous), smash %zu px, mismatches %zu, "
                    "zero-area %llu, no-sample %llu\n",
                    set == &slivers ? "sub-pixel-wide slivers" : "sub-pixel triangles", set->size(), rc.inside,
                    rc.ambiguous, rc.smash, rc.mismatches, (unsigned long long)ctx.stats().triangles_zero_area,
                    (unsigned long long)ctx.stats().triangles_no_samples);
        EXPECT_EQ(rc.mismatches, 0u);
        EXPECT_LE(rc.smash, rc.inside + rc.ambiguous);
        EXPECT_GE(rc.smash, rc.inside);
        EXPECT_EQ(s.nonfinite, 0u);
        expect_tiles_accounted(ctx);
    }
}

// 1e5-pixel-long slivers whose far vertices lie 5e4 px outside the viewport (inside the 2^19 guard
// band): the covered pixels match the inside test and the analytic area; u is finite and linear.
TEST(StressRaster, HundredThousandPixelSlivers) {
    const int w = 320, h = 240;
    const double L = 5e4;
    // Horizontal: apex at x = -L, base at x = +L, 12 px tall there (about 6 px across the viewport).
    const Tri horiz{{-L, L, L}, {120, 126, 114}};
    // Diagonal along (0.8, 0.6), 3 px wide at its far end.
    const double ang = 0.6535, dx = std::cos(ang), dy = std::sin(ang), nx = -dy, ny = dx;
    const Tri diag{{160 - L * dx, 160 + L * dx + 1.5 * nx, 160 + L * dx - 1.5 * nx},
                   {120 - L * dy, 120 + L * dy + 1.5 * ny, 120 + L * dy - 1.5 * ny}};
    for (int which = 0; which < 2; ++which) {
        const Tri& t = which == 0 ? horiz : diag;
        auto ctx = make_context(w, h, 2, 16);
        SmBindShader(pass_vertex_shader());
        SmBindShader(uv_fragment_shader());
        std::vector<V> v;
        for (int i = 0; i < 3; ++i) v.push_back(at_window(t.x[i], t.y[i], 0, i == 0 ? 0.0f : 1.0f, 0, 0, 0, w, h));
        ctx.reset_stats();
        draw(ctx, v);
        const RefCount rc = compare_coverage(ctx, {t}, 0.02);
        const Scan s = scan(ctx);
        // Analytic area inside the viewport: thickness(x) integrated (horizontal) / length x width (diagonal).
        double area;
        if (which == 0) {
            area = 0;
            for (int x = 0; x < w; ++x) area += 12 * (x + 0.5 + L) / (2 * L);
        } else {
            area = 0;  // the band crosses the viewport; width at parameter s along the axis: 3 (s + L) / 2L
            for (double sx = -400; sx < 400; sx += 0.01) {
                const double cx = 160 + sx * dx, cy = 120 + sx * dy;
                if (cx >= 0 && cx < w && cy >= 0 && cy < h) area += 0.01 * 3 * (sx + L) / (2 * L);
            }
        }
        // u is 0 at the apex and 1 at the base: u = (distance along the axis from the apex) / 2L.
        const auto& fb = ctx.framebuffer();
        double worst_u = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float* c = fb.color(x, y);
                if (c[3] <= 0) continue;
                const double along = which == 0 ? x + 0.5 - t.x[0] : (x + 0.5 - t.x[0]) * dx + (y + 0.5 - t.y[0]) * dy;
                worst_u = std::max(worst_u, std::fabs(c[0] - along / (2 * L)));
            }
        std::printf("[stress] %s sliver: reference %zu px (+%zu ambiguous), smash %zu px, mismatches %zu, "
                    "analytic area %.1f, worst |u - u_exact| %.3g, clipped %llu\n",
                    which == 0 ? "horizontal" : "diagonal", rc.inside, rc.ambiguous, rc.smash, rc.mismatches, area,
                    worst_u, (unsigned long long)ctx.stats().triangles_clipped);
        EXPECT_EQ(rc.mismatches, 0u);
        EXPECT_NEAR(double(rc.smash), area, 0.03 * area + 8);
        EXPECT_GT(rc.smash, 0u);
        EXPECT_EQ(s.nonfinite, 0u);
        EXPECT_LT(worst_u, 1e-4);
        expect_tiles_accounted(ctx);
    }
}

// The eye inside a closed sphere (radius 1, centre 0.6 away): triangles behind and beside the eye
// cross the near plane and w = 0 and are clipped; every pixel is covered exactly once.
TEST(StressClip, CameraInsideAClosedMesh) {
    SphereFixture f;
    f.scene.mesh = examples::make_sphere(5, 7, 1.0f);  // large triangles: some straddle the near plane on screen
    for (size_t k = 0; k < f.scene.mesh.vertex_count(); ++k)
        for (int ch = 3; ch < 6; ++ch) f.scene.mesh.vertices[8 * k + ch] *= -1;  // inward normals
    f.scene.attrs.modelview = glm::translate(glm::mat4(1), glm::vec3(0.3f, 0.2f, 0.5f));
    f.scene.attrs.light_position = glm::vec3(0, 0.1f, -0.1f);
    const Scan s = f.render();
    const auto& st = f.ctx.stats();
    std::printf("[stress] camera inside: covered %zu of %d, fragments_covered %llu, clipped %llu -> %llu pieces, "
                "NaN %zu\n",
                s.covered, 160 * 120, (unsigned long long)st.fragments_covered,
                (unsigned long long)st.triangles_clipped, (unsigned long long)st.triangles_from_clipping, s.nan);
    EXPECT_EQ(s.covered, size_t(160 * 120));
    EXPECT_EQ(st.fragments_covered, uint64_t(160 * 120));
    EXPECT_GT(st.triangles_clipped, 0u);
    EXPECT_EQ(s.nonfinite, 0u);
    expect_tiles_accounted(f.ctx);
}

// near 0.01, far 1e5 (ratio 1e7): two screen-filling planes 1e-3 z apart, the far one drawn first
// (the tie goes to it under GL_LESS). Depth resolution at view distance Z is about 1e-5/Z against
// float's 6e-8 near 1: they must resolve up to Z = 10; farther is reported.
TEST(StressDepth, FarNearRatio1e7) {
    const int w = 160, h = 120;
    const glm::dmat4 P = glm::perspective(glm::radians(45.0), double(w) / h, 0.01, 1e5);
    auto plane = [&](double z, float u) {
        std::vector<V> v;
        const double e = 2 * z;
        const glm::dvec4 c[4] = {P * glm::dvec4(-e, -e, -z, 1), P * glm::dvec4(e, -e, -z, 1),
                                 P * glm::dvec4(e, e, -z, 1), P * glm::dvec4(-e, e, -z, 1)};
        for (int i : {0, 1, 2, 0, 2, 3})
            v.push_back({u, 0, float(c[i].x), float(c[i].y), float(c[i].z), float(c[i].w)});
        return v;
    };
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    for (double Z : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
        size_t fight[2] = {0, 0};
        for (int order = 0; order < 2; ++order) {
            auto ctx = make_context(w, h, 2, 16);
            ctx.depth_test(true);
            ctx.depth_func(pipeline::DepthFunc::Less);
            const auto near_p = plane(Z, 0.25f), far_p = plane(Z * (1 + 1e-3), 0.75f);
            ctx.reset_stats();
            draw(ctx, order == 0 ? far_p : near_p);
            draw(ctx, order == 0 ? near_p : far_p);
            const Scan s = scan(ctx);
            EXPECT_EQ(s.covered, size_t(w * h)) << Z;
            EXPECT_EQ(s.nonfinite, 0u) << Z;
            expect_tiles_accounted(ctx, 2);
            for (int p = 0; p < w * h; ++p) fight[order] += std::fabs(ctx.framebuffer().color()[4 * p] - 0.25f) > 0.1f;
        }
        std::printf("[stress] near 0.01 far 1e5, planes at %g and %g: z-fighting px %zu (far first), %zu (near "
                    "first) of %d\n",
                    Z, Z * (1 + 1e-3), fight[0], fight[1], w * h);
        if (Z <= 10) {
            EXPECT_EQ(fight[0], 0u) << Z;
            EXPECT_EQ(fight[1], 0u) << Z;
        }
    }
}
