// The rasterizer's coverage: exact against an independent inside test, watertight on meshes, and
// docs/precision.md's stress cases 13-15 (large coordinates, centres on edges, snapping).
#include <gtest/gtest.h>

#include <random>

#include "pipeline/pipeline_helpers.hpp"

using namespace smash;
using namespace smash::test;

namespace {

// An inside test written independently of the rasterizer: window coordinates snapped to 1/256,
// orientation in __int128, and the tie rule stated geometrically: a pixel centre on an edge belongs
// to the triangle if the edge's inward normal points right (a left edge), or straight down (a top
// edge, the window's y axis pointing up).
bool inside(const double (&x)[3], const double (&y)[3], int px, int py) {
    __int128 X[3], Y[3];
    for (int i = 0; i < 3; ++i) X[i] = std::llrint(x[i] * 256), Y[i] = std::llrint(y[i] * 256);
    const __int128 sx = __int128(px) * 256 + 128, sy = __int128(py) * 256 + 128;
    auto orient = [](__int128 ax, __int128 ay, __int128 bx, __int128 by, __int128 cx, __int128 cy) {
        return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    };
    const __int128 area = orient(X[0], Y[0], X[1], Y[1], X[2], Y[2]);
    if (area == 0) return false;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        // Signed so that the third vertex is on the positive side.
        __int128 s = orient(X[j], Y[j], X[k], Y[k], sx, sy);
        if (area < 0) s = -s;
        if (s < 0) return false;
        if (s == 0) {
            // Inward normal of edge j->k: perpendicular to it, towards vertex i.
            __int128 nx = -(Y[k] - Y[j]), ny = X[k] - X[j];
            if (orient(X[j], Y[j], X[k], Y[k], X[i], Y[i]) < 0) nx = -nx, ny = -ny;
            if (!(nx > 0 || (nx == 0 && ny < 0))) return false;
        }
    }
    return true;
}

// Draws the triangle in both windings and checks every pixel of the 64x64 framebuffer against
// inside(); returns the pixels it covers (both windings).
size_t expect_coverage_exact(pipeline::Context& ctx, const double (&x)[3], const double (&y)[3], int n) {
    size_t covered = 0;
    for (int winding = 0; winding < 2; ++winding) {
        ctx.clear(true, true);
        std::vector<V> t;
        for (int k : {0, winding ? 2 : 1, winding ? 1 : 2}) t.push_back(at_window(x[k], y[k]));
        draw(ctx, t);
        const std::vector<uint8_t> got = coverage(ctx);
        for (int py = 0; py < 64; ++py)
            for (int px = 0; px < 64; ++px) {
                const bool want = inside(x, y, px, py);
                EXPECT_EQ(got[py * 64 + px], want)
                    << "triangle " << n << " winding " << winding << " pixel (" << px << ", " << py << ")";
                if (got[py * 64 + px] != want) return covered;
                covered += want;
            }
    }
    return covered;
}

struct Raster : ::testing::Test {
    void SetUp() override {
        SmBindShader(pass_vertex_shader());
        SmBindShader(uv_fragment_shader());
    }
};

}  // namespace

TEST_F(Raster, CoveredPixelsEqualAnIndependentInsideTest) {
    auto ctx = make_context(64, 64, 1, 16);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> coord(-20 * 256, 84 * 256);
    std::uniform_int_distribution<int> centre(-4, 68);
    size_t total = 0;
    for (int n = 0; n < 300; ++n) {
        double x[3], y[3];
        for (int k = 0; k < 3; ++k) {
            // Every third vertex on a pixel centre, so that edges run through centres.
            if (n % 3 == k) x[k] = centre(rng) + 0.5, y[k] = centre(rng) + 0.5;
            else x[k] = coord(rng) / 256.0, y[k] = coord(rng) / 256.0;
        }
        if (n % 7 == 0) y[1] = y[0];  // horizontal edges: the top/bottom tie
        if (n % 5 == 0) x[2] = x[1];  // vertical edges: the left/right tie
        total += expect_coverage_exact(ctx, x, y, n);
    }
    EXPECT_GT(total, 50000u);  // the triangles did cover something
}

// Edge values of blocks are computed in int32 unless a triangle's edges are too long for it
// (|A| + |B| beyond ~5461 pixels), then in int64: triangles on both sides of that limit, each
// with a vertex near the framebuffer so that its edges cross it.
TEST_F(Raster, CoverageIsExactOnBothSidesOfTheInt32EdgeLimit) {
    auto ctx = make_context(64, 64, 1, 16);
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> near(-8 * 256, 72 * 256), far(-3600 * 256, 3600 * 256);
    size_t total = 0, narrow = 0, wide = 0;
    for (int n = 0; n < 200; ++n) {
        double x[3], y[3];
        x[0] = near(rng) / 256.0, y[0] = near(rng) / 256.0;
        for (int k = 1; k < 3; ++k) x[k] = x[0] + far(rng) / 256.0, y[k] = y[0] + far(rng) / 256.0;
        double longest = 0;  // max over edges of |dx| + |dy|, in pixels
        for (int i = 0; i < 3; ++i)
            longest = std::max(longest, std::fabs(x[(i + 1) % 3] - x[i]) + std::fabs(y[(i + 1) % 3] - y[i]));
        (longest * 3 * 256 * 256 < double(1 << 30) ? narrow : wide) += 1;
        total += expect_coverage_exact(ctx, x, y, n);
    }
    EXPECT_GT(narrow, 40u);
    EXPECT_GT(wide, 40u);
    EXPECT_GT(total, 100000u);
}

namespace {

// A jittered grid of vertices covering more than the framebuffer, split into triangles with
// random diagonals and random windings; returns the triangles' window coordinates.
std::vector<std::array<double, 6>> random_mesh(std::mt19937& rng, int n, double x0, double y0, double cell) {
    // Jitter below a quarter cell keeps every quad convex, so either diagonal gives a proper
    // triangulation (checked below: no triangle flips orientation).
    std::uniform_int_distribution<int> jitter(-int(cell * 256 * 0.2), int(cell * 256 * 0.2));
    std::vector<double> gx((n + 1) * (n + 1)), gy(gx.size());
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const bool border = i == 0 || j == 0 || i == n || j == n;
            // Some vertices exactly on pixel centres: the hardest case for the tie rule.
            const bool on_centre = (i + j) % 4 == 0 && cell >= 8;
            double x = x0 + i * cell, y = y0 + j * cell;
            if (!border) {
                if (on_centre) x = std::floor(x) + 0.5, y = std::floor(y) + 0.5;
                else x += jitter(rng) / 256.0, y += jitter(rng) / 256.0;
            }
            gx[j * (n + 1) + i] = x, gy[j * (n + 1) + i] = y;
        }
    std::vector<std::array<double, 6>> tris;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            int t[2][3];
            if (rng() % 2) t[0][0] = a, t[0][1] = b, t[0][2] = d, t[1][0] = a, t[1][1] = d, t[1][2] = c;
            else t[0][0] = a, t[0][1] = b, t[0][2] = c, t[1][0] = b, t[1][1] = d, t[1][2] = c;
            for (auto& q : t) {
                const double area =
                    (gx[q[1]] - gx[q[0]]) * (gy[q[2]] - gy[q[0]]) - (gx[q[2]] - gx[q[0]]) * (gy[q[1]] - gy[q[0]]);
                EXPECT_GT(area, 0) << "the test mesh folds";
                if (rng() % 2) std::swap(q[1], q[2]);
                tris.push_back({gx[q[0]], gy[q[0]], gx[q[1]], gy[q[1]], gx[q[2]], gy[q[2]]});
            }
        }
    return tris;
}

// Draws the triangles and checks that every pixel was covered exactly once: all pixels covered
// and as many fragments as pixels.
void expect_exactly_once(pipeline::Context& ctx, const std::vector<std::array<double, 6>>& tris, int vx, int vy, int vw,
                         int vh, int rx0, int ry0, int rx1, int ry1) {
    ctx.viewport(vx, vy, vw, vh);
    ctx.clear(true, true);
    ctx.reset_stats();
    std::vector<V> verts;
    for (const auto& t : tris)
        for (int k = 0; k < 3; ++k) verts.push_back(at_window(t[2 * k], t[2 * k + 1], 0, 0, 0, vx, vy, vw, vh));
    draw(ctx, verts);
    const std::vector<uint8_t> got = coverage(ctx);
    size_t missed = 0, region = 0;
    for (int y = ry0; y <= ry1; ++y)
        for (int x = rx0; x <= rx1; ++x) missed += !got[size_t(y) * ctx.width() + x], ++region;
    EXPECT_EQ(missed, 0u) << "pixels no triangle covered";
    size_t outside = 0;
    for (size_t i = 0; i < got.size(); ++i) outside += got[i];
    EXPECT_EQ(outside, region) << "pixels covered outside the mesh's region";
    EXPECT_EQ(ctx.stats().fragments_covered, region) << "fragments beyond one per pixel: some covered twice";
}

}  // namespace

TEST_F(Raster, RandomMeshesCoverEveryPixelExactlyOnce) {
    auto ctx = make_context(64, 64, 1, 16);
    std::mt19937 rng(11);
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 4 + trial * 3;  // cells from 18 px down to 2.5 px
        const auto tris = random_mesh(rng, n, -3.0, -3.0, 70.0 / n);
        expect_exactly_once(ctx, tris, 0, 0, 64, 64, 0, 0, 63, 63);
    }
}

TEST_F(Raster, FanAroundAPixelCentreCoversItOnce) {
    auto ctx = make_context(64, 64);
    const double cx = 32.5, cy = 32.5, pi = 3.14159265358979;
    std::vector<std::array<double, 6>> tris;
    const int n = 24;
    for (int k = 0; k < n; ++k) {
        const double a0 = 2 * pi * k / n, a1 = 2 * pi * (k + 1) / n;
        auto sn = [](double v) { return std::round(v * 256) / 256; };
        tris.push_back({cx, cy, sn(cx + 20 * std::cos(a0)), sn(cy + 20 * std::sin(a0)), sn(cx + 20 * std::cos(a1)),
                        sn(cy + 20 * std::sin(a1))});
    }
    ctx.reset_stats();
    std::vector<V> verts;
    for (const auto& t : tris)
        for (int k = 0; k < 3; ++k) verts.push_back(at_window(t[2 * k], t[2 * k + 1]));
    draw(ctx, verts);
    const auto got = coverage(ctx);
    size_t covered = 0;
    for (auto g : got) covered += g;
    EXPECT_EQ(got[32 * 64 + 32], 1);
    EXPECT_EQ(ctx.stats().fragments_covered, covered);
}

// docs/precision.md case 13: a shared edge near x = 16383.996 and one between vertices at +-2^15.
TEST_F(Raster, SharedEdgesAtLargeCoordinatesCoverEachPixelOnce) {
    {
        // A framebuffer 16400 wide; the viewport is 32768 wide so that window coordinates map
        // exactly to clip coordinates.
        auto ctx = make_context(16400, 8, 1, 64);
        const double e0 = 16383.99609375, e1 = 16384.00390625;  // 16384 -+ 1/256
        std::vector<std::array<double, 6>> tris = {
            {16370, -2, e0, -2, e1, 10},
            {16370, -2, e1, 10, 16370, 10},  // left of the edge
            {e0, -2, 16398, -2, 16398, 10},
            {e0, -2, 16398, 10, e1, 10},  // right of it
        };
        expect_exactly_once(ctx, tris, 0, 0, 32768, 8, 16370, 0, 16397, 7);
    }
    {
        auto ctx = make_context(64, 64);
        const double f = 32768;
        std::vector<std::array<double, 6>> tris = {{-f, -f, f, -f, f, f}, {-f, -f, f, f, -f, f}};
        expect_exactly_once(ctx, tris, 0, 0, 64, 64, 0, 0, 63, 63);
        std::vector<std::array<double, 6>> skew = {{-f, -f + 7.25, f, f - 3.5, -f, f},
                                                   {-f, -f + 7.25, f, -f, f, f - 3.5}};
        expect_exactly_once(ctx, skew, 0, 0, 64, 64, 0, 0, 63, 63);
    }
}

// docs/precision.md case 14: pixel centres exactly on a top edge and on a left edge, both windings.
TEST_F(Raster, CentresOnTopAndLeftEdgesBelongToTheTriangle) {
    auto ctx = make_context(64, 64);
    // Right triangle with its top edge on row 40's centres and its left edge on column 10's.
    const double L = 10.5, T = 40.5, B = 20.5, R = 30.5;
    for (int winding = 0; winding < 2; ++winding) {
        ctx.clear(true, true);
        std::vector<V> t = {at_window(L, T), at_window(L, B), at_window(R, T)};
        if (winding) std::swap(t[1], t[2]);
        draw(ctx, t);
        const auto got = coverage(ctx);
        EXPECT_EQ(got[40 * 64 + 15], 1) << "top edge centre, winding " << winding;
        EXPECT_EQ(got[30 * 64 + 10], 1) << "left edge centre, winding " << winding;
        EXPECT_EQ(got[40 * 64 + 10], 1) << "top-left corner, winding " << winding;
        EXPECT_EQ(got[20 * 64 + 10], 0) << "bottom vertex: on the left edge but also the hypotenuse";
        EXPECT_EQ(got[40 * 64 + 30], 0) << "right end of the top edge lies on the (right) hypotenuse";
    }
    // The mirror image: the centres lie on a bottom and a right edge and are not covered.
    for (int winding = 0; winding < 2; ++winding) {
        ctx.clear(true, true);
        std::vector<V> t = {at_window(R, B), at_window(R, T), at_window(L, B)};
        if (winding) std::swap(t[1], t[2]);
        draw(ctx, t);
        const auto got = coverage(ctx);
        EXPECT_EQ(got[20 * 64 + 15], 0) << "bottom edge centre, winding " << winding;
        EXPECT_EQ(got[30 * 64 + 30], 0) << "right edge centre, winding " << winding;
        EXPECT_EQ(got[21 * 64 + 29], 1) << "just inside, winding " << winding;
    }
}

// docs/precision.md case 15: vertices at k + 1/512 snap deterministically (round half to even), and
// triangles that are zero-area after snapping produce nothing.
TEST_F(Raster, HalfSubpixelVerticesSnapDeterministicallyAndDegenerateOnesVanish) {
    auto ctx = make_context(64, 64);
    const double h = 1.0 / 512;
    // 256 k + 0.5 rounds to the even 256 k; 256 k + 1.5 rounds to 256 k + 2.
    std::vector<V> a = {at_window(5 + h, 5 + h), at_window(50 + h, 9 + h), at_window(20 + h, 47 + h)};
    std::vector<V> b = {at_window(5, 5), at_window(50, 9), at_window(20, 47)};
    draw(ctx, a);
    const auto ga = coverage(ctx);
    ctx.clear(true, true);
    draw(ctx, b);
    EXPECT_EQ(ga, coverage(ctx));
    ctx.clear(true, true);
    std::vector<V> c = {at_window(5 + 3 * h, 5), at_window(50, 9), at_window(20, 47)};
    std::vector<V> d = {at_window(5 + 2.0 / 256, 5), at_window(50, 9), at_window(20, 47)};
    draw(ctx, c);
    const auto gc = coverage(ctx);
    ctx.clear(true, true);
    draw(ctx, d);
    EXPECT_EQ(gc, coverage(ctx));

    ctx.clear(true, true);
    ctx.reset_stats();
    // Not collinear in float, collinear once snapped.
    draw(ctx, {at_window(10, 10), at_window(20, 20), at_window(30 + h, 30)});
    EXPECT_EQ(ctx.stats().triangles_zero_area, 1u);
    EXPECT_EQ(ctx.stats().fragments_covered, 0u);
    for (uint8_t g : coverage(ctx)) ASSERT_EQ(g, 0);
}

TEST_F(Raster, StripsAndFansMatchTriangleLists) {
    auto ctx = make_context(64, 64);
    std::vector<V> strip = {at_window(2, 2), at_window(2, 30), at_window(30, 4), at_window(33, 40), at_window(60, 3)};
    draw(ctx, strip, pipeline::Primitive::TriangleStrip);
    const auto gs = coverage(ctx);
    ctx.clear(true, true);
    draw(ctx, {strip[0], strip[1], strip[2], strip[2], strip[1], strip[3], strip[2], strip[3], strip[4]});
    EXPECT_EQ(gs, coverage(ctx));
    ctx.clear(true, true);
    ctx.reset_stats();
    std::vector<V> fan = {at_window(32, 32), at_window(60, 32), at_window(32, 60), at_window(4, 32), at_window(32, 4)};
    draw(ctx, fan, pipeline::Primitive::TriangleFan);
    EXPECT_EQ(ctx.stats().triangles_in, 3u);
    EXPECT_EQ(coverage(ctx)[40 * 64 + 40], 1);
    EXPECT_EQ(coverage(ctx)[20 * 64 + 40], 0);  // the fan's missing quarter
}

// Binning's 8-wide path (indexed triangle lists) against its scalar path (the same triangles drawn
// in immediate mode): random triangles of each kind binning tells apart (small ones of both
// windings, steep and flat in depth, zero-area ones, slivers between pixel centres, ones past the
// vector path's 128-pixel sides, ones inside the view volume but off the frame (the viewport
// reaches 10 pixels past it), partly off, crossing the near plane, with a NaN vertex), in draws
// whose last step has 1 to 8 lanes, a second draw over the first (depth floors of both windings), tiles of 16 and 12
// pixels, 1 and 4 samples, culling off and of back faces: every counter and every bit alike.
TEST_F(Raster, IndexedListsBinAsTheirTrianglesOneByOne) {
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> unit(0, 1);
    const int w = 100, h = 70;
    const auto make = [&](int count) {
        std::vector<V> v;
        for (int i = 0; i < count; ++i) {
            const int kind = int(rng() % 9);
            double x = 2 + (w - 4) * unit(rng), y = 2 + (h - 4) * unit(rng);
            double s = 0.5 + 6 * unit(rng);
            if (kind == 3) s = 130 + 200 * unit(rng);              // sides past 128 pixels
            if (kind == 4) x = w + 1 + 7 * unit(rng), s = 1;       // off the frame, in the viewport
            if (kind == 5) x = -4 * unit(rng), y = h * unit(rng);  // partly off the frame
            double px[3] = {x, x + s * unit(rng), x - s * unit(rng)}, py[3] = {y, y + s * unit(rng), y + s};
            if (kind == 1)  // collinear, on whole pixels
                px[0] = std::round(px[0]), px[1] = std::round(px[1]), py[0] = std::round(py[0]),
                py[1] = std::round(py[1]), px[2] = 2 * px[1] - px[0], py[2] = 2 * py[1] - py[0];
            if (kind == 2)  // a sliver between pixel centres
                x = std::floor(x) + 0.55, y = std::floor(y) + 0.55, px[0] = x, px[1] = x + 0.3, px[2] = x, py[0] = y,
                py[1] = y, py[2] = y + 0.3;
            const double z = 1.6 * unit(rng) - 0.8, slope = i % 2 ? 0.3 : 1e-4;
            const bool swap = rng() % 2;
            for (int k : {0, swap ? 2 : 1, swap ? 1 : 2}) {
                V p = at_window(px[k], py[k], z + slope * unit(rng), float(unit(rng)), 0, -10, -10, w + 20, h + 20);
                if (kind == 6 && k == 0) p.z = -3;                                       // crosses the near plane
                if (kind == 7 && k == 1) p.x = std::numeric_limits<float>::quiet_NaN();  // not finite
                if (kind == 8) p.x *= 2, p.y *= 2, p.z *= 2, p.w = 2;                    // w != 1
                v.push_back(p);
            }
        }
        return v;
    };
    for (int count : {201, 9, 64}) {
        const std::vector<V> first = make(count), second = make(count + 3);
        for (int samples : {1, 4})
            for (int tile : {16, 12})
                for (pipeline::CullMode cull : {pipeline::CullMode::None, pipeline::CullMode::Back}) {
                    std::string stats[2];
                    pipeline::Stats counts;
                    std::vector<float> color[2], depth[2];
                    for (int indexed = 0; indexed < 2; ++indexed) {
                        pipeline::ContextOptions o;
                        o.width = w, o.height = h, o.threads = 2, o.tile_size = tile, o.samples = samples;
                        pipeline::Context c(o);
                        c.depth_test(true);
                        c.cull(cull);
                        c.viewport(-10, -10, w + 20, h + 20);
                        for (const std::vector<V>* v : {&first, &second}) {
                            if (indexed) {
                                // The vertices listed backwards, each triangle's indices in order.
                                std::vector<V> rev(v->rbegin(), v->rend());
                                std::vector<uint32_t> idx;
                                for (size_t k = 0; k < v->size(); ++k) idx.push_back(uint32_t(v->size() - 1 - k));
                                c.param_pointer(0, 2, sizeof(V), &rev[0].u, rev.size());
                                c.param_pointer(1, 4, sizeof(V), &rev[0].x, rev.size());
                                c.draw_elements(pipeline::Primitive::Triangles, int(idx.size()), idx.data());
                            } else {
                                draw(c, *v);
                            }
                        }
                        stats[indexed] = pipeline::to_string(c.stats());
                        counts = c.stats();
                        color[indexed] = copy_of(c.framebuffer().color());
                        depth[indexed] = copy_of(c.framebuffer().depth());
                    }
                    const std::string what = std::to_string(count) + " triangles, " + std::to_string(samples) +
                                             " samples, tiles of " + std::to_string(tile) + ", cull " +
                                             std::to_string(int(cull));
                    EXPECT_EQ(stats[0], stats[1]) << what;
                    EXPECT_TRUE(same_bits(color[0], color[1])) << what;
                    EXPECT_TRUE(same_bits(depth[0], depth[1])) << what;
                    if (count == 9) continue;  // every kind met in the larger draws (both draws' counters)
                    EXPECT_GT(counts.triangles_clipped, 0u) << what;
                    EXPECT_GT(counts.triangles_nonfinite, 0u) << what;
                    EXPECT_GT(counts.triangles_zero_area, 0u) << what;
                    EXPECT_EQ(counts.triangles_no_samples > 0, samples == 1) << what;  // boxes grow by samples' reach
                    EXPECT_GT(counts.triangles_offscreen, 0u) << what;
                    EXPECT_GT(counts.triangles_below_floor, 0u) << what;
                    EXPECT_GT(counts.bin_entries, counts.triangles_binned) << what;
                    EXPECT_EQ(counts.triangles_culled > 0, cull == pipeline::CullMode::Back) << what;
                }
    }
}
