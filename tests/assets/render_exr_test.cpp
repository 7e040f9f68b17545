// smash-render's frames as compositing tools see them: frame numbers from --frame-start, patterns
// in --out, Z as the distance from the camera, the standard header attributes; read back by
// smash's reader, by OpenEXR's exrheader and by OpenImageIO's oiiotool (each tool's part skipped,
// saying so, where the tool is not installed).
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <smash/pipeline/exr.hpp>

#include "files.hpp"

namespace smash {
namespace {

using asset_test::CliRun;
using asset_test::run_command;
using asset_test::scratch;
namespace fs = std::filesystem;

const std::string date = "SOURCE_DATE_EPOCH=1798761600";  // 2027-01-01 00:00:00 UTC

CliRun render(const std::string& args) { return run_command(date + " " + SMASH_RENDER + " " + args); }

bool have(const char* tool) { return run_command(std::string("command -v ") + tool).rc == 0; }

TEST(SmashRenderExr, FrameNumbersFollowTheStartAndThePattern) {
    const fs::path d = scratch("exr-numbers");
    const std::string small = "phong --width 32 --height 24 ";
    CliRun r = render(small + "--frames 2 --frame-start 1001 --out " + (d / "shot.####.exr").string());
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_TRUE(fs::exists(d / "shot.1001.exr") && fs::exists(d / "shot.1002.exr")) << r.out;
    EXPECT_NE(r.out.find("frames 1001-1002 of 1001-1002: 2 rendered"), std::string::npos) << r.out;

    // A range in frame numbers, printf's pattern, an upper-case extension; frame 1002 is the
    // sequence's second, at t0 + dt.
    r = render(small + "--frames 3 --frame-start 1001 --frame-range 1002:1002 --dt 0.5 --out " +
               (d / "f_%05d.EXR").string());
    ASSERT_EQ(r.rc, 0) << r.out;
    ASSERT_TRUE(fs::exists(d / "f_01002.EXR")) << r.out;
    const pipeline::ExrImage img = pipeline::read_exr((d / "f_01002.EXR").string());
    const std::string key = img.attributes.at("smashRender");
    EXPECT_NE(key.find("frame=1002 "), std::string::npos) << key;
    EXPECT_NE(key.find(" t=0.5 "), std::string::npos) << key;

    // One frame with a pattern is numbered too; without one, a file name as given.
    r = render(small + "--out " + (d / "one.#.exr").string());
    EXPECT_EQ(r.rc, 0) << r.out;
    EXPECT_TRUE(fs::exists(d / "one.0.exr"));
    r = render(small + "--out " + (d / "plain.Exr").string());
    EXPECT_EQ(r.rc, 0) << r.out;
    EXPECT_TRUE(fs::exists(d / "plain.Exr"));
}

TEST(SmashRenderExr, OutputsThatAreNotExrOrADirectoryAreRefused) {
    const fs::path d = scratch("exr-bad-out");
    const struct {
        std::string args, message;
    } cases[] = {
        {"--out " + (d / "frame.png").string(), "names a .png file; smash-render writes OpenEXR"},
        {"--out " + (d / "frame.TIFF").string(), "names a .tiff file"},
        {"--out " + (d / "f_%s.exr").string(), "is not a frame number pattern"},
        {"--out " + (d / "f_####").string(), "has a frame number pattern but does not end in .exr"},
        {"--frame-start 10 --frame-range 5:6", "starts before the sequence's first frame, 10 (--frame-start 10)"},
        {"--frame-start 10 --frames 2 --frame-range 10:12", "goes past the sequence's last frame, 11"},
    };
    for (const auto& c : cases) {
        const CliRun r = render("phong --width 8 --height 8 " + c.args);
        EXPECT_EQ(r.rc, 2) << c.args << "\n" << r.out;
        EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
    }
    EXPECT_TRUE(fs::is_empty(d)) << "nothing created, no folder named frame.png";
}

// The phong sphere (radius 0.75, centre 3 from the eye): Z from 2.25 at its front to the
// silhouette's distance, infinity around it.
struct PhongFrame : testing::Test {
    // ctest runs each of these tests in a process of its own, two at a time: a folder per process
    // (one shared folder was emptied by one test's set-up while another read the frame in it).
    static void SetUpTestSuite() {
        dir = scratch("exr-phong-" + std::to_string(::getpid()));
        const CliRun r = render("phong --width 96 --height 64 --out " + (dir / "phong.exr").string());
        ASSERT_EQ(r.rc, 0) << r.out;
    }
    static void TearDownTestSuite() { fs::remove_all(dir); }
    static std::string file() { return (dir / "phong.exr").string(); }
    static inline fs::path dir;
};

TEST_F(PhongFrame, ZIsTheDistanceFromTheCameraAndTheHeaderIsStandard) {
    const pipeline::ExrImage img = pipeline::read_exr(file());
    ASSERT_EQ(img.depth.size(), size_t(96 * 64));
    float nearest = std::numeric_limits<float>::infinity();
    size_t background = 0;
    for (float z : img.depth) {
        if (std::isinf(z)) {
            ++background;
            continue;
        }
        nearest = std::min(nearest, z);
        EXPECT_TRUE(z > 2.24f && z < 3.0f) << z;
    }
    EXPECT_NEAR(nearest, 2.25f, 0.002f);  // the front of the sphere, tessellated
    EXPECT_GT(background, 96u * 64 / 2);
    EXPECT_EQ(img.capture_date, "2027:01:01 00:00:00");
    EXPECT_FALSE(img.owner.empty());
    EXPECT_NE(img.description.find("scene=phong"), std::string::npos) << img.description;
    EXPECT_NE(img.description.find("smash-render " + std::string(img.attributes.at("smashVersion"))), std::string::npos)
        << img.description;
    ASSERT_TRUE(img.frames_per_second);
    EXPECT_EQ(img.frames_per_second->first, 30);
    EXPECT_EQ(img.frames_per_second->second, 1u);
    ASSERT_TRUE(img.world_to_camera);
    EXPECT_FLOAT_EQ((*img.world_to_camera)[14], -3.0f) << "the world origin 3 in front of the eye";
}

TEST_F(PhongFrame, OpenExrsOwnToolReadsTheHeader) {
    if (!have("exrheader")) GTEST_SKIP() << "exrheader (Debian's openexr package) is not installed";
    const CliRun r = run_command("exrheader " + file());
    ASSERT_EQ(r.rc, 0) << r.out;
    for (const char* line :
         {"capDate (type string): \"2027:01:01 00:00:00\"", "utcOffset (type float): 0",
          "framesPerSecond (type rational): 30/1", "worldToCamera (type m44f)", "worldToNDC (type m44f)",
          "Z, 32-bit floating-point", "comments (type string): \"scene=phong", "owner (type string)"})
        EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
}

TEST_F(PhongFrame, OpenImageIoReadsZAndTheCamera) {
    if (!have("oiiotool")) GTEST_SKIP() << "oiiotool (Debian's openimageio-tools package) is not installed";
    CliRun r = run_command("oiiotool " + file() + " --ch Z --printstats");
    ASSERT_EQ(r.rc, 0) << r.out;
    const size_t at = r.out.find("Stats Min: ");
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_NEAR(std::atof(r.out.c_str() + at + 11), 2.25, 0.002) << r.out;
    EXPECT_EQ(r.out.find("InfCount: 0"), std::string::npos) << "the background is +inf\n" << r.out;
    r = run_command("oiiotool --info -v " + file());
    ASSERT_EQ(r.rc, 0) << r.out;
    // OpenImageIO's names for them: owner is its Copyright, capDate its DateTime, comments its
    // ImageDescription.
    for (const char* attribute :
         {"worldToCamera: 1, 0, ", "worldToNDC: ", "DateTime: \"2027:01:01 00:00:00\"", "framesPerSecond: 30/1",
          "ImageDescription: \"scene=phong", "Copyright: ", "Z (float)"})
        EXPECT_NE(r.out.find(attribute), std::string::npos) << attribute << "\n" << r.out;
}

}  // namespace
}  // namespace smash
