// The EXR conventions compositing tools read: Z as the distance from the camera along its view
// axis (+inf where nothing was drawn), the window depth under its own name when no camera is
// given, and the standard attributes (comments, owner, capDate, utcOffset, framesPerSecond,
// worldToCamera, worldToNDC).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <smash/error.hpp>
#include <smash/pipeline/exr.hpp>
#include <smash/pipeline/framebuffer.hpp>
#include <smash/sm.h>

#include "pipeline/scratch_dir.hpp"

using namespace smash;
using namespace smash::pipeline;
namespace fs = std::filesystem;

namespace {

struct ExrConventions : test::ScratchDir {
    ExrConventions() : ScratchDir("smash-exr-conventions-") {}
    static constexpr int W = 64, H = 16;
    const glm::mat4 view = glm::lookAt(glm::vec3(1, 2, 5), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0));
    const glm::mat4 projection = glm::perspective(glm::radians(50.0f), float(W) / H, 0.1f, 100.0f);

    static std::array<float, 16> flat(const glm::mat4& m) {
        std::array<float, 16> r{};
        for (int i = 0; i < 16; ++i) r[size_t(i)] = m[i / 4][i % 4];
        return r;
    }
    ExrCamera camera(float depth_near = 0, float depth_far = 1) const {
        ExrCamera c;
        c.world_to_camera = flat(view);
        c.projection = flat(projection);
        c.depth_near = depth_near, c.depth_far = depth_far;
        return c;
    }
    // Distances from the near plane to the far one (logarithmically), and the window depth each
    // has under `projection` in the depth range [n, f], as the rasterizer stores it (float).
    static double distance_of(int pixel) { return 0.1 * std::pow(1000.0, double(pixel) / (W * H - 2)); }
    float window_of(double distance, float n, float f) const {
        const double a = projection[2][2], b = projection[3][2];
        const double ndc = b / distance - a;  // clip z = a z + b, clip w = -z = distance
        return float(n + (f - n) * (ndc + 1) / 2);
    }
    // The distance a window depth stands for, from the projection's two depth terms alone (not
    // the writer's general inverse): ndc = b / D - a.
    double expected(float window, float n, float f) const {
        const double a = projection[2][2], b = projection[3][2];
        const double ndc = 2 * (double(window) - n) / (double(f) - n) - 1;
        return b / (ndc + a);
    }
    Framebuffer frame(float n, float f) const {
        Framebuffer fb(W, H, 16);
        for (int p = 0; p < W * H; ++p) *fb.depth(p % W, p / W) = p == W * H - 1 ? f : window_of(distance_of(p), n, f);
        return fb;
    }
};

TEST_F(ExrConventions, ZIsTheDistanceAlongTheViewAxisAndInfinityWhereNothingWasDrawn) {
    for (const auto& [n, f] : {std::pair<float, float>(0, 1), {0.25f, 0.75f}}) {
        const Framebuffer fb = frame(n, f);
        ExrOptions o;
        o.depth = true;
        o.camera = camera(n, f);
        const std::string path = (dir / "z.exr").string();
        write_exr(path, fb, o);
        const ExrImage img = read_exr(path);
        ASSERT_EQ(img.depth.size(), size_t(W * H));
        EXPECT_TRUE(img.window_depth.empty()) << "the window depth is not kept beside Z";
        double worst = 0;
        for (int p = 0; p < W * H - 1; ++p) {
            const float window = *fb.depth(p % W, p / W);
            if (window == f) continue;  // a distance so close to the far plane that it rounds onto it
            const double want = expected(window, n, f), got = img.depth[size_t(p)];
            worst = std::max(worst, std::fabs(got - want) / want);
        }
        // Z is a float: half an ULP of the result, and the inverse's rounding of similar size.
        EXPECT_LT(worst, 2e-7) << "depth range [" << n << ", " << f << "]";
        EXPECT_NEAR(img.depth[0], 0.1, 1e-6);  // the near plane
        EXPECT_EQ(img.depth[size_t(W * H - 1)], std::numeric_limits<float>::infinity());
    }
}

TEST_F(ExrConventions, WithoutACameraTheWindowDepthHasItsOwnName) {
    const Framebuffer fb = frame(0, 1);
    ExrOptions o;
    o.depth = true;
    const std::string path = (dir / "window.exr").string();
    write_exr(path, fb, o);
    const ExrImage img = read_exr(path);
    EXPECT_TRUE(img.depth.empty()) << "no Z without the projection to make it";
    ASSERT_EQ(img.window_depth.size(), size_t(W * H));
    for (int p = 0; p < W * H; ++p) EXPECT_EQ(img.window_depth[size_t(p)], *fb.depth(p % W, p / W)) << p;
    EXPECT_FALSE(img.world_to_camera || img.world_to_ndc);
}

TEST_F(ExrConventions, StandardAttributesRoundTrip) {
    Framebuffer fb(8, 8, 16);
    ExrOptions o;
    o.description = "scene=test 8x8";
    o.owner = "ada";
    o.capture_time = 1798761600;
    o.frames_per_second = std::pair<int, unsigned>(30000, 1001);
    o.camera = camera();
    o.attributes = {{"smashVersion", "0.1.0"}};
    const std::string path = (dir / "attributes.exr").string();
    write_exr(path, fb, o);
    const ExrImage img = read_exr(path);
    EXPECT_EQ(img.description, "scene=test 8x8");
    EXPECT_EQ(img.owner, "ada");
    EXPECT_EQ(img.capture_date, "2027:01:01 00:00:00");
    ASSERT_TRUE(img.frames_per_second);
    EXPECT_EQ(img.frames_per_second->first, 30000);
    EXPECT_EQ(img.frames_per_second->second, 1001u);
    ASSERT_TRUE(img.world_to_camera && img.world_to_ndc);
    EXPECT_EQ(*img.world_to_camera, flat(view));
    const std::array<float, 16> ndc = flat(projection * view);
    for (size_t i = 0; i < 16; ++i) EXPECT_NEAR((*img.world_to_ndc)[i], ndc[i], 1e-6 * (1 + std::fabs(ndc[i]))) << i;
    EXPECT_EQ(img.attributes, o.attributes) << "the standard strings are fields, not extra attributes";

    write_exr(path, fb, {});
    const ExrImage bare = read_exr(path);
    EXPECT_TRUE(bare.description.empty() && bare.owner.empty() && bare.capture_date.empty());
    EXPECT_FALSE(bare.frames_per_second || bare.world_to_camera);
}

TEST_F(ExrConventions, StandardNamesAsExtraAttributesAndASingularCameraAreRefused) {
    Framebuffer fb(8, 8, 16);
    const std::string path = (dir / "refused.exr").string();
    for (const char* name : {"comments", "owner", "capDate", "worldToNDC", "framesPerSecond"}) {
        ExrOptions o;
        o.attributes[name] = "x";
        try {
            write_exr(path, fb, o);
            ADD_FAILURE() << name << " was written as an extra attribute";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("pick another name"), std::string::npos) << e.what();
        }
    }
    ExrOptions o;
    o.depth = true;
    o.camera = camera();
    o.camera->projection = {};  // all zeros
    try {
        write_exr(path, fb, o);
        ADD_FAILURE() << "a singular projection was written";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("projection matrix is singular"), std::string::npos) << e.what();
    }
    o.camera = camera(0.5f, 0.5f);
    EXPECT_THROW(write_exr(path, fb, o), Error) << "an empty depth range";
    EXPECT_FALSE(fs::exists(path));
}

TEST_F(ExrConventions, TheCApiWritesZWithTheContextsDepthRange) {
    SmContext* c = nullptr;
    ASSERT_EQ(smCreateContext(W, H, 1, 0, &c), SM_OK);
    smMakeCurrent(c);
    smDepthRange(0.25f, 0.75f);
    smClearDepth(0.75f);
    smClear(SM_DEPTH_BUFFER_BIT);
    const std::array<float, 16> v = flat(view), p = flat(projection);
    const std::string path = (dir / "c.exr").string();
    ASSERT_EQ(smWriteEXRCamera(path.c_str(), SM_EXR_DEPTH, "c camera", v.data(), p.data()), SM_OK);
    const ExrImage img = read_exr(path);
    ASSERT_EQ(img.depth.size(), size_t(W * H));
    EXPECT_EQ(img.depth[0], std::numeric_limits<float>::infinity()) << "cleared to the far end of the depth range";
    EXPECT_EQ(img.description, "c camera");
    EXPECT_EQ(smWriteEXRCamera(path.c_str(), SM_EXR_DEPTH, "", nullptr, p.data()), SM_INVALID_VALUE);
    smDestroyContext(c);
}

}  // namespace
