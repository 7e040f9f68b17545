// The depth test: functions, submission order, the early test before shading (counted as
// rejected fragments) and the late test when the fragment shader moves depth.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "pipeline/pipeline_helpers.hpp"

using namespace smash;
using namespace smash::test;

namespace {

// A quad over window x in [x0, x1], y in [y0, y1], clip z `z`, texture coordinate u = `u`.
std::vector<V> quad(double x0, double x1, double z, float u, double y0 = 8, double y1 = 56) {
    const V a = at_window(x0, y0, z, u), b = at_window(x1, y0, z, u), c = at_window(x1, y1, z, u),
            d = at_window(x0, y1, z, u);
    return {a, b, c, a, c, d};
}

struct Depth : ::testing::Test {
    pipeline::Context ctx = make_context(64, 64, 2, 16);
    void SetUp() override {
        SmBindShader(pass_vertex_shader());
        SmBindShader(uv_fragment_shader());
        ctx.depth_test(true);
    }
    float u_at(int x, int y) { return ctx.framebuffer().color(x, y)[0]; }
    float z_at(int x, int y) { return *ctx.framebuffer().depth(x, y); }
    void frame(const std::vector<V>& first, const std::vector<V>& second) {
        ctx.clear(true, true);
        ctx.reset_stats();
        draw(ctx, first);
        draw(ctx, second);
    }
};

// Near quad over x 8..40 at z = -0.6 (window 0.2), far quad over x 24..56 at z = 0.2 (window 0.6):
// they overlap on x 24..40, 16 columns x 48 rows.
const auto near_q = quad(8, 40, -0.6, 0.25f);
const auto far_q = quad(24, 56, 0.2, 0.75f);
constexpr size_t quad_px = 32 * 48, overlap_px = 16 * 48;

// One draw of `tris` with the depth test `f` through a context made with `o` (a 64x64 frame):
// its colour, depth and counters; u_at(x, y) is the first colour channel there.
struct DrawRun {
    std::vector<float> color, depth;
    pipeline::Stats stats;
    float u_at(int x, int y) const { return color[4 * (size_t(y) * 64 + size_t(x))]; }
};
DrawRun render(const std::vector<V>& tris, pipeline::DepthFunc f, pipeline::ContextOptions o) {
    o.width = 64, o.height = 64;
    pipeline::Context c(o);
    c.depth_test(true);
    c.depth_func(f);
    draw(c, tris);
    return {copy_of(c.framebuffer().color()), copy_of(c.framebuffer().depth()), c.stats()};
}

// Without ([0]) and with ([1]) skipping hidden triangles and overdrawn fragments.
std::array<DrawRun, 2> render_skipping(const std::vector<V>& tris, pipeline::DepthFunc f) {
    std::array<DrawRun, 2> run;
    for (bool skip : {false, true}) {
        pipeline::ContextOptions o;
        o.threads = 2, o.tile_size = 16, o.skip_overdraw = o.skip_hidden = skip;  // as make_context
        run[skip] = render(tris, f, o);
    }
    return run;
}

}  // namespace

TEST_F(Depth, LessKeepsTheNearestWhateverTheOrder) {
    frame(far_q, near_q);
    EXPECT_EQ(u_at(30, 30), 0.25f);
    EXPECT_EQ(u_at(50, 30), 0.75f);
    EXPECT_FLOAT_EQ(z_at(30, 30), 0.2f);
    EXPECT_EQ(ctx.stats().fragments_early_z_rejected, 0u);
    EXPECT_EQ(ctx.stats().fragments_shaded, 2 * quad_px);

    frame(near_q, far_q);
    EXPECT_EQ(u_at(30, 30), 0.25f);
    EXPECT_FLOAT_EQ(z_at(30, 30), 0.2f);
    EXPECT_FLOAT_EQ(z_at(50, 30), 0.6f);
    EXPECT_FLOAT_EQ(z_at(2, 2), 1.0f);
    // The far quad's hidden part failed the test before shading, or one of its triangles was
    // hidden behind the near quad over its whole box: not shaded.
    const auto& st = ctx.stats();
    EXPECT_EQ(st.fragments_covered - st.fragments_early_z_rejected, 2 * quad_px - overlap_px);
    EXPECT_EQ(st.fragments_shaded, 2 * quad_px - overlap_px);
    EXPECT_GT(st.triangles_hidden, 0u) << "the far quad lies behind the near one in some tiles";
}

// In one draw, a fragment that a later one of the same tile covers again is not shaded, and a
// triangle behind the depth buffer over its box in a tile is not rasterized there; the picture
// and the depth are those of every fragment tested and shaded.
TEST_F(Depth, OverdrawnFragmentsAndHiddenTrianglesAreSkippedExactly) {
    std::vector<V> far_near = far_q, near_far = near_q;
    far_near.insert(far_near.end(), near_q.begin(), near_q.end());
    near_far.insert(near_far.end(), far_q.begin(), far_q.end());
    for (pipeline::DepthFunc f :
         {pipeline::DepthFunc::Less, pipeline::DepthFunc::LEqual, pipeline::DepthFunc::Always}) {
        for (const auto* tris : {&far_near, &near_far}) {
            const auto run = render_skipping(*tris, f);
            EXPECT_TRUE(same_bits(run[0].color, run[1].color));
            EXPECT_TRUE(same_bits(run[0].depth, run[1].depth));
            const pipeline::Stats& s = run[1].stats;
            const pipeline::Stats& all = run[0].stats;  // every fragment tested and shaded
            const bool covered_again = tris == &far_near || f == pipeline::DepthFunc::Always;
            EXPECT_EQ(s.fragments_overdrawn, covered_again ? overlap_px : 0u);
            EXPECT_EQ(s.fragments_shaded + s.fragments_overdrawn, all.fragments_shaded);
            EXPECT_EQ(s.fragments_shaded, 2 * quad_px - overlap_px);
            EXPECT_EQ(s.fragments_covered - s.fragments_early_z_rejected,
                      all.fragments_covered - all.fragments_early_z_rejected);
            EXPECT_EQ(s.triangles_hidden > 0, tris == &near_far && f != pipeline::DepthFunc::Always);
            EXPECT_EQ(all.fragments_overdrawn + all.triangles_hidden, 0u);
        }
    }
}

TEST_F(Depth, AlwaysLetsTheLastWin) {
    ctx.depth_func(pipeline::DepthFunc::Always);
    frame(near_q, far_q);
    EXPECT_EQ(u_at(30, 30), 0.75f);
    EXPECT_FLOAT_EQ(z_at(30, 30), 0.6f);
}

TEST_F(Depth, EqualDepthsTieByFunction) {
    const auto again = quad(24, 56, -0.6, 0.75f);  // same depth as near_q
    ctx.depth_func(pipeline::DepthFunc::Less);
    frame(near_q, again);
    EXPECT_EQ(u_at(30, 30), 0.25f) << "GL_LESS: the first of equal depths stays";
    ctx.depth_func(pipeline::DepthFunc::LEqual);
    frame(near_q, again);
    EXPECT_EQ(u_at(30, 30), 0.75f) << "GL_LEQUAL: the second of equal depths wins";
    ctx.depth_func(pipeline::DepthFunc::Greater);
    ctx.clear_depth(0);
    frame(near_q, far_q);
    EXPECT_EQ(u_at(30, 30), 0.75f);
}

TEST_F(Depth, DisabledTestNeitherTestsNorWrites) {
    ctx.depth_test(false);
    frame(far_q, near_q);
    EXPECT_EQ(u_at(30, 30), 0.25f);
    frame(near_q, far_q);
    EXPECT_EQ(u_at(30, 30), 0.75f);
    EXPECT_EQ(z_at(30, 30), 1.0f);
}

TEST_F(Depth, ShaderThatMovesDepthIsTestedAfterShading) {
    SmBindShader(depth_bias_fragment_shader());  // depth * 0.5: no early test possible
    frame(near_q, far_q);
    EXPECT_EQ(u_at(30, 30), 0.25f);
    EXPECT_FLOAT_EQ(z_at(30, 30), 0.1f);
    EXPECT_FLOAT_EQ(z_at(50, 30), 0.3f);
    EXPECT_EQ(ctx.stats().fragments_early_z_rejected, 0u);
    EXPECT_EQ(ctx.stats().fragments_shaded, 2 * quad_px);
    EXPECT_EQ(ctx.stats().fragments_depth_failed, overlap_px);
    SmBindShader(uv_fragment_shader());
}

TEST_F(Depth, DepthMaskOffTestsWithoutWriting) {
    ctx.depth_write(false);
    frame(far_q, near_q);
    EXPECT_EQ(u_at(30, 30), 0.25f);
    EXPECT_EQ(z_at(30, 30), 1.0f);
}

// The early test runs on whole 4x4 blocks in vectors for Less and LEqual, and per fragment for the
// other functions and for blocks that reach past the framebuffer's edge, and with lanes packed
// boxes up to 8 pixels wide go by stamps of 8 pixels (rows of 8, or 4x2; Less, LEqual): a 61x43
// framebuffer (edge blocks per fragment, stamps cut at the top) and a 64x48 one (all blocks in
// vectors), the latter also without skipping hidden triangles and overdrawn fragments and with
// whole blocks shaded (no stamps), render the
// same overlapping triangles to the same colour and depth bits wherever all have pixels, for every
// function.
TEST_F(Depth, BlockAndPerFragmentTestsAgree) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> xy(-8, 72), z(-0.9, 0.9), u(0, 1);
    std::vector<V> tris;
    for (int n = 0; n < 400; ++n) {
        const double cx = xy(rng), cy = xy(rng);
        for (int k = 0; k < 3; ++k) {
            const double d = n % 3 == 0 ? 6 : n % 3 == 1 ? 9 : 30;  // small and large triangles
            tris.push_back(at_window(cx + d * (u(rng) - 0.5), cy + d * (u(rng) - 0.5), z(rng), float(u(rng))));
        }
        if (n % 10 == 0) tris.insert(tris.end(), tris.end() - 3, tris.end());  // equal depths
    }
    for (pipeline::DepthFunc f : {pipeline::DepthFunc::Less, pipeline::DepthFunc::LEqual, pipeline::DepthFunc::Greater,
                                  pipeline::DepthFunc::GEqual, pipeline::DepthFunc::NotEqual}) {
        const float clear_z = f == pipeline::DepthFunc::Greater || f == pipeline::DepthFunc::GEqual ? 0.0f : 1.0f;
        std::vector<float> color[4], depth[4];
        size_t rejected[4];
        // v = 2: no triangle skipped as hidden, no fragment as overdrawn; v = 3: whole blocks.
        for (int v = 0; v < 4; ++v) {
            pipeline::ContextOptions o;
            o.width = v ? 64 : 61, o.height = v ? 48 : 43, o.threads = 1, o.tile_size = 16;
            o.skip_overdraw = o.skip_hidden = v != 2;
            o.pack_fragments = v != 3;
            pipeline::Context c(o);
            c.viewport(0, 0, 64, 64);
            c.depth_test(true);
            c.depth_func(f);
            c.clear_depth(clear_z);
            c.clear(true, true);
            draw(c, tris);
            for (int y = 0; y < 43; ++y)
                for (int x = 0; x < 61; ++x) {
                    const float* p = c.framebuffer().color(x, y);
                    color[v].insert(color[v].end(), p, p + 4);
                    depth[v].push_back(*c.framebuffer().depth(x, y));
                }
            rejected[v] = c.stats().fragments_early_z_rejected;
        }
        for (int v = 1; v < 4; ++v) {
            EXPECT_EQ(color[0], color[v]) << "depth function " << int(f) << ", variant " << v;
            EXPECT_EQ(depth[0], depth[v]) << "depth function " << int(f) << ", variant " << v;
        }
        if (f != pipeline::DepthFunc::NotEqual) {
            EXPECT_GT(rejected[0], 1000u) << "depth function " << int(f) << ": the triangles hardly overlap";
        }
    }
}

// Stamps keep edge values in int32 only where every value their rows reach fits; nearly vertical
// slivers whose vertices lie 150 000 pixels above and below the frame (inside the guard band,
// so not clipped) have boxes a few pixels wide in each tile but edge values far past 2^31 there,
// and must take the block path: the same colour and depth bits as whole blocks shaded (no stamps).
TEST_F(Depth, NarrowBoxesOfFarReachingSliversCoverLikeBlocks) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> x(2, 60), w(0.3, 6), z(-0.9, 0.9), u(0, 1);
    std::vector<V> tris;
    for (int n = 0; n < 40; ++n) {
        const double x0 = x(rng), dx = w(rng), lean = 4 * (u(rng) - 0.5);
        tris.push_back(at_window(x0 - lean, -150000, z(rng), float(u(rng))));
        tris.push_back(at_window(x0 + dx + lean, 150000.3, z(rng), float(u(rng))));
        tris.push_back(at_window(x0 + lean, 150000, z(rng), float(u(rng))));
    }
    std::vector<float> color[2], depth[2];
    size_t covered = 0;
    for (int v = 0; v < 2; ++v) {
        pipeline::ContextOptions o;
        o.width = 64, o.height = 48, o.threads = 1, o.tile_size = 16;
        o.pack_fragments = v == 0;
        pipeline::Context c(o);
        c.viewport(0, 0, 64, 64);
        c.depth_test(true);
        c.clear(true, true);
        draw(c, tris);
        color[v] = copy_of(c.framebuffer().color());
        depth[v] = copy_of(c.framebuffer().depth());
        if (v == 0) covered = c.stats().fragments_covered;
    }
    EXPECT_GT(covered, 2000u);
    EXPECT_TRUE(same_bits(color[0], color[1]));
    EXPECT_TRUE(same_bits(depth[0], depth[1]));
}

// Slivers (down to a hundredth of a pixel thick, up to the whole frame long) and tiny triangles,
// with depths close together, stacked many deep, some drawn twice (ties everywhere): the
// hidden-triangle bound and the overdraw skip still change no bit of colour or depth, for Less
// and LEqual.
TEST_F(Depth, SkippingIsExactOnSliversAndDeepStacks) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> xy(-4, 68), unit(0, 1), z(0.2, 0.21);
    std::vector<V> tris;
    for (int n = 0; n < 1500; ++n) {
        const double x = xy(rng), y = xy(rng), a = 6.2832 * unit(rng);
        const double len = n % 2 ? 80 * unit(rng) : 3 * unit(rng), thick = n % 4 == 1 ? 0.01 : 0.5 + 3 * unit(rng);
        const double dx = std::cos(a), dy = std::sin(a);
        const float u = float(unit(rng));
        tris.push_back(at_window(x, y, z(rng), u));
        tris.push_back(at_window(x + len * dx, y + len * dy, z(rng), u));
        tris.push_back(at_window(x + len * dx - thick * dy, y + len * dy + thick * dx, z(rng), u));
        if (n % 5 == 0) {  // the same triangle again, another colour: a tie at every pixel
            for (int k = 0; k < 3; ++k) tris.push_back(tris[tris.size() - 3]);
            for (size_t k = tris.size() - 3; k < tris.size(); ++k) tris[k].u = 1 - u;
        }
    }
    for (pipeline::DepthFunc f : {pipeline::DepthFunc::Less, pipeline::DepthFunc::LEqual}) {
        const auto run = render_skipping(tris, f);
        EXPECT_TRUE(same_bits(run[0].color, run[1].color)) << "depth function " << int(f);
        EXPECT_TRUE(same_bits(run[0].depth, run[1].depth)) << "depth function " << int(f);
        EXPECT_GT(run[1].stats.triangles_hidden, 20u) << "the stack hides triangles";
        EXPECT_GT(run[1].stats.fragments_overdrawn, 100u);
    }
}

namespace {

// The triangles of `t` facing the other way (their last two vertices swapped).
std::vector<V> reversed(std::vector<V> t) {
    for (size_t k = 0; k < t.size(); k += 3) std::swap(t[k + 1], t[k + 2]);
    return t;
}

// In submission order or with front faces first.
DrawRun render_order(const std::vector<V>& tris, pipeline::DepthFunc f, bool front_first, int samples, int tile,
                     int threads) {
    pipeline::ContextOptions o;
    o.threads = threads, o.tile_size = tile, o.samples = samples, o.front_first = front_first;
    return render(tris, f, o);
}

}  // namespace

// Front faces first (ContextOptions::front_first) gives the bits of submission order: triangles of
// one depth each (exact at every pixel) drawn twice, facing front and back in either order with
// other colours, tie at every pixel they share, and the first (Less) or the last (LEqual) in
// submission order must win however the tile reorders them. A far back-facing quad under a near
// front-facing one on the right is then skipped as hidden. One sample and 4x MSAA (ties per
// sample).
TEST_F(Depth, FrontFacesFirstKeepSubmissionOrderAtTies) {
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> x(-4, 36), y(-4, 68), unit(0, 1);
    std::vector<V> tris;
    const auto add = [&](const std::vector<V>& t) {
        for (const V& v : t) tris.push_back(v);
    };
    // At (20, 30): a back face first, then a front face at its depth.
    add(reversed(quad(12, 28, -0.2, 0.25f)));
    add(quad(12, 28, -0.2, 0.75f));
    for (int n = 0; n < 300; ++n) {
        const double x0 = x(rng), y0 = y(rng), z = n % 3 ? 0.1 * std::floor(10 * unit(rng)) - 0.5 : unit(rng) - 0.5;
        std::vector<V> t;
        for (int k = 0; k < 3; ++k)
            t.push_back(at_window(x0 + 12 * unit(rng), y0 + 12 * unit(rng), z, float(unit(rng))));
        std::vector<V> other = reversed(t);  // the same triangle facing the other way, another colour
        for (V& v : other) v.u = 1 - v.u;
        add(n % 2 ? other : t);
        add(n % 2 ? t : other);
    }
    add(reversed(quad(40, 64, 0.6, 0.1f)));
    add(quad(40, 64, -0.6, 0.9f));
    for (int samples : {1, 4})
        for (pipeline::DepthFunc f : {pipeline::DepthFunc::Less, pipeline::DepthFunc::LEqual}) {
            const DrawRun in_order = render_order(tris, f, false, samples, 16, 2);
            const DrawRun front = render_order(tris, f, true, samples, 16, 2);
            EXPECT_TRUE(same_bits(in_order.color, front.color))
                << "depth function " << int(f) << ", samples " << samples;
            EXPECT_TRUE(same_bits(in_order.depth, front.depth))
                << "depth function " << int(f) << ", samples " << samples;
            EXPECT_GT(front.stats.triangles_hidden, in_order.stats.triangles_hidden)
                << "the far quad behind the near one";
            if (samples == 1) {  // (at 4x a sample of this pixel lies in a random triangle)
                EXPECT_EQ(front.u_at(20, 30), f == pipeline::DepthFunc::Less ? 0.25f : 0.75f)
                    << "depth function " << int(f);
            }
        }
}

// The same across a flush of the stage inside the tile (8 192 lanes: four layers of a 64x64
// tile), which forgets which staged fragment covers each pixel: a back face submitted first ties
// with the front face that wrote the left half's depth before the flush, and wins (Less) or loses
// (LEqual) as in submission order.
TEST_F(Depth, FrontFacesFirstKeepSubmissionOrderAcrossAFlush) {
    const auto rect = [](double x0, double x1, double z, float u) { return quad(x0, x1, z, u, 0, 64); };
    std::vector<V> tris;
    for (const auto& part : {reversed(rect(0, 32, -0.4, 0.1f)),  // back, ties with the left half's front face
                             rect(0, 64, 0.0, 0.2f), rect(0, 32, -0.4, 0.3f), rect(32, 64, -0.6, 0.4f),
                             rect(32, 64, -0.8, 0.5f) /* past the stage: a flush */, rect(32, 64, -0.9, 0.6f)})
        for (const V& v : part) tris.push_back(v);
    for (int samples : {1, 4})
        for (pipeline::DepthFunc f : {pipeline::DepthFunc::Less, pipeline::DepthFunc::LEqual}) {
            const DrawRun in_order = render_order(tris, f, false, samples, 64, 1);
            const DrawRun front = render_order(tris, f, true, samples, 64, 1);
            EXPECT_TRUE(same_bits(in_order.color, front.color))
                << "depth function " << int(f) << ", samples " << samples;
            for (const DrawRun* r : {&in_order, &front}) {
                EXPECT_EQ(r->u_at(10, 30), f == pipeline::DepthFunc::Less ? 0.1f : 0.3f) << "depth function " << int(f);
                EXPECT_EQ(r->u_at(50, 30), 0.6f);
            }
        }
}

// Depth floors (binning's bound below each triangle's depth, against the depth buffer's regions
// before set-up) skip no triangle with a fragment that passes: 4x4-pixel squares of one depth
// each over the frame, small triangles and slivers over its left half drawn, then drawn again by a second draw (its
// tiles hold their depth) each moved nearer or farther by up to 2^-10 of the depth range, some by
// less than a float step of its depth, and a far layer behind everything. The same bits as
// without skipping, for Less and LEqual, 1 and 4 samples, with triangles skipped by their floors.
TEST_F(Depth, DepthFloorsSkipNoTriangleThatShows) {
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> xy(-4, 68), unit(0, 1);
    const double moves[] = {-1e-3, -0x1p-20, -0x1p-24, 0, 0x1p-24, 0x1p-20, 1e-3};
    std::vector<V> first, second;
    for (int n = 0; n < 256; ++n) {
        const double x = 4 * (n % 16), y = 4 * (n / 16), z = -0.2 + 0.1 * unit(rng);
        const float u = float(unit(rng));
        const double m = moves[n % 7];
        for (V v : quad(x, x + 4, z, u, y, y + 4)) {
            first.push_back(v);
            second.push_back((v.z += float(m), v.u = 1 - u, v));
        }
    }
    for (int n = 0; n < 600; ++n) {  // over the left half
        const double x = 0.5 * xy(rng), y = xy(rng), a = 6.2832 * unit(rng), base = -0.4 + 0.02 * unit(rng);
        const double len = n % 3 ? 1 + 3 * unit(rng) : 30 * unit(rng), thick = n % 3 ? 1 + 2 * unit(rng) : 0.05;
        const double dx = std::cos(a), dy = std::sin(a);
        const double px[3] = {x, x + len * dx, x + len * dx - thick * dy};
        const double py[3] = {y, y + len * dy, y + len * dy + thick * dx};
        const float u = float(unit(rng));
        for (int k = 0; k < 3; ++k) {
            const double z = base + 0.01 * unit(rng);
            first.push_back(at_window(px[k], py[k], z, u));
            second.push_back(at_window(px[k], py[k], z + moves[n % 7], 1 - u));
        }
    }
    for (int k = 0; k < 40; ++k)  // far, behind both layers
        for (const V& v : quad(1.6 * k, 1.6 * k + 1.6, 0.5, 0.5f)) second.push_back(v);
    for (int samples : {1, 4})
        for (pipeline::DepthFunc f : {pipeline::DepthFunc::Less, pipeline::DepthFunc::LEqual}) {
            DrawRun run[2];
            for (bool skip : {false, true}) {
                pipeline::ContextOptions o;
                o.width = 64, o.height = 64, o.threads = 2, o.tile_size = 16, o.samples = samples;
                o.skip_hidden = skip;
                pipeline::Context c(o);
                c.depth_test(true);
                c.depth_func(f);
                draw(c, first);
                c.reset_stats();
                draw(c, second);
                run[skip] = {copy_of(c.framebuffer().color()), copy_of(c.framebuffer().depth()), c.stats()};
            }
            const std::string what =
                "depth function " + std::to_string(int(f)) + ", samples " + std::to_string(samples);
            EXPECT_TRUE(same_bits(run[0].color, run[1].color)) << what;
            EXPECT_TRUE(same_bits(run[0].depth, run[1].depth)) << what;
            EXPECT_GT(run[1].stats.triangles_below_floor, 200u) << what;
            EXPECT_EQ(run[0].stats.triangles_below_floor, 0u) << what;
            EXPECT_LE(run[1].stats.triangles_below_floor, run[1].stats.triangles_hidden) << what;
        }
}

// Each triangle's depth floor lies at or below the least depth the rasterizer gives it. Random
// small triangles and slivers, with steep and nearly flat depths, are each drawn alone for their
// least depth z, then drawn again (indexed) over a depth buffer holding the next float above z,
// cleared so and then drawn on outside the triangle's regions of the tile: no floor may hide
// one. Over a buffer 2^-8 nearer than z, the nearly flat ones are skipped by their floors. 1 and
// 4 samples.
TEST_F(Depth, EachFloorLiesBelowItsTrianglesLeastDepth) {
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> unit(0, 1);
    const auto draw_indexed = [](pipeline::Context& c, const std::vector<V>& v) {
        c.param_pointer(0, 2, sizeof(V), &v[0].u, v.size());
        c.param_pointer(1, 4, sizeof(V), &v[0].x, v.size());
        const uint32_t idx[3] = {0, 1, 2};
        c.draw_elements(pipeline::Primitive::Triangles, 3, idx);
    };
    const auto at = [](double x, double y, double z) { return at_window(x, y, z, 0.75f, 0, 0, 0, 16, 16); };
    const std::vector<V> dummy = {at(13.6, 13.6, 0), at(15, 13.6, 0), at(15, 15, 0)};  // pixel (14, 14)
    for (int samples : {1, 4}) {
        pipeline::ContextOptions o;
        o.width = 16, o.height = 16, o.tile_size = 16, o.samples = samples;
        pipeline::Context c(o);
        c.depth_test(true);
        int tested = 0, flat = 0, flat_skipped = 0;
        for (int i = 0; i < 300; ++i) {
            // Inside the tile's top-left 8x8 pixels (regions of 2x2: those of rows and columns 0-3).
            const double x = 1 + 5 * unit(rng), y = 1 + 5 * unit(rng), a = 6.2832 * unit(rng);
            const double len = i % 3 ? 0.5 + 2 * unit(rng) : 5 * unit(rng), thick = i % 3 ? 0.5 + 2 * unit(rng) : 0.08;
            const double slope = i % 2 ? 0.6 * (unit(rng) - 0.5) : 1e-4 * (unit(rng) - 0.5),
                         base = 1.6 * unit(rng) - 0.8;
            const double px[3] = {x, x + len * std::cos(a), x + len * std::cos(a) - thick * std::sin(a)};
            const double py[3] = {y, y + len * std::sin(a), y + len * std::sin(a) + thick * std::cos(a)};
            std::vector<V> tri;
            for (int k = 0; k < 3; ++k) tri.push_back(at(px[k], py[k], base + slope * unit(rng)));
            c.clear_depth(1);
            c.clear(true, true);
            draw_indexed(c, tri);
            float least = 1;
            for (float z : c.framebuffer().depth()) least = std::min(least, z);
            if (!(least < 1)) continue;  // no sample covered
            ++tested;
            for (bool nearer : {false, true}) {
                c.clear_depth(nearer ? least - 0x1p-8f : std::nextafter(least, 2.0f));
                c.clear(true, true);
                draw(c, dummy);
                c.reset_stats();
                draw_indexed(c, tri);
                const uint64_t below = c.stats().triangles_below_floor;
                if (!nearer) {
                    EXPECT_EQ(below, 0u) << "triangle " << i << ", samples " << samples << ", least depth " << least;
                } else if (i % 2 == 0) {
                    ++flat, flat_skipped += int(below);
                }
            }
        }
        EXPECT_GT(tested, 150) << samples;
        EXPECT_GT(flat_skipped, flat * 3 / 4) << "of " << flat << " nearly flat triangles, samples " << samples;
    }
}
