// EXR output: a round trip through OpenEXR (read back by read_exr, the one EXR file's reader),
// orientation, the description (comments), half and float, the window depth; bad paths give clear errors and no file.
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "pipeline/pipeline_helpers.hpp"
#include "pipeline/scratch_dir.hpp"

using namespace smash;
using namespace smash::pipeline;
using namespace smash::test;
namespace fs = std::filesystem;

namespace {

struct Exr : ScratchDir {
    Exr() : ScratchDir("smash-exr-test-") {}
    Context ctx = make_context(48, 32, 2, 16);
    void SetUp() override {
        ScratchDir::SetUp();
        SmBindShader(pass_vertex_shader());
        SmBindShader(uv_fragment_shader());
        ctx.depth_test(true);
        ctx.clear_color(0.0f, 0.0f, 0.125f, 0.0f);
        ctx.clear(true, true);
        // A triangle in the lower-left corner only: orientation shows.
        draw(ctx, {at_window(0, 0, -0.5, 0, 0, 0, 0, 48, 32), at_window(40, 0, 0.25, 1, 0, 0, 0, 48, 32),
                   at_window(0, 24, 0.5, 0, 1, 0, 0, 48, 32)});
    }
    size_t files() const { return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator())); }
};

}  // namespace

TEST_F(Exr, FloatRoundTripIsExactWithDepthAndDescription) {
    const std::string path = (dir / "frame.exr").string();
    ExrOptions o;
    o.half = false;
    o.depth = true;
    o.description = "scene=test triangle 48x32";
    ctx.write_exr(path, o);
    EXPECT_EQ(files(), 1u) << "no temporary file left behind";
    const ExrImage img = read_exr(path);
    EXPECT_EQ(img.width, 48);
    EXPECT_EQ(img.height, 32);
    EXPECT_FALSE(img.half);
    EXPECT_EQ(img.description, o.description);
    EXPECT_EQ(img.rgba, copy_of(ctx.framebuffer().color()));
    EXPECT_TRUE(img.depth.empty()) << "no camera given: no Z";
    EXPECT_EQ(img.window_depth, copy_of(ctx.framebuffer().depth()));
    EXPECT_EQ(img.rgba[3], 1.0f);                       // pixel (0, 0): bottom left, covered
    EXPECT_EQ(img.rgba[4 * (31 * 48 + 47) + 3], 0.0f);  // top right: clear colour
    EXPECT_EQ(img.rgba[4 * (31 * 48 + 47) + 2], 0.125f);
}

TEST_F(Exr, HalfRoundTripKeepsHalfPrecision) {
    const std::string path = (dir / "half.exr").string();
    ctx.write_exr(path);
    const ExrImage img = read_exr(path);
    EXPECT_TRUE(img.half);
    EXPECT_TRUE(img.depth.empty());
    const auto& want = ctx.framebuffer().color();
    ASSERT_EQ(img.rgba.size(), want.size());
    size_t differ = 0;
    for (size_t i = 0; i < want.size(); ++i) {
        EXPECT_NEAR(img.rgba[i], want[i], std::abs(want[i]) * (1.0 / 2048) + 1e-7) << i;
        differ += img.rgba[i] != want[i];
    }
    EXPECT_GT(differ, 0u) << "interpolated texcoords are not all representable in half";
}

TEST_F(Exr, OverwritesAtomically) {
    const std::string path = (dir / "again.exr").string();
    ctx.write_exr(path);
    const auto first = fs::file_size(path);
    ctx.clear(true, true);
    ctx.write_exr(path);
    EXPECT_NE(fs::file_size(path), first);
    EXPECT_EQ(files(), 1u);
}

TEST_F(Exr, BadPathsAreClearErrorsAndWriteNothing) {
    auto error = [&](const std::string& path) {
        try {
            ctx.write_exr(path);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string missing = error((dir / "no" / "such" / "dir.exr").string());
    EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
    EXPECT_NE(missing.find("no/such"), std::string::npos) << missing;
    EXPECT_NE(error("").find("empty"), std::string::npos);
    EXPECT_NE(error(dir.string()).find("directory"), std::string::npos);
    EXPECT_NE(error((dir / "x.exr" / "").string()).find("directory"), std::string::npos);
    EXPECT_EQ(files(), 0u);

    SmContext* c = nullptr;
    ASSERT_EQ(smCreateContext(8, 8, 1, 0, &c), SM_OK);
    smMakeCurrent(c);
    EXPECT_EQ(smWriteEXR((dir / "none" / "f.exr").c_str(), 0, "x"), SM_IO_ERROR);
    EXPECT_NE(std::string(smGetErrorString()).find("cannot write EXR"), std::string::npos);
    EXPECT_EQ(smWriteEXR((dir / "ok.exr").c_str(), SM_EXR_FLOAT | SM_EXR_DEPTH, "c api"), SM_OK);
    EXPECT_EQ(read_exr((dir / "ok.exr").string()).description, "c api");
    smDestroyContext(c);
    EXPECT_THROW(read_exr((dir / "missing.exr").string()), Error);
}
