// The EXR header's extra string attributes (ExrOptions::attributes, ExrImage::attributes), which
// smash-render's --resume and smash-farm's final check read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <smash/error.hpp>
#include <smash/pipeline/exr.hpp>
#include <smash/pipeline/framebuffer.hpp>
#include <string>
#include <vector>

namespace {

using namespace smash;
using namespace smash::pipeline;

std::string scratch(const char* name) {
    const auto dir = std::filesystem::temp_directory_path() / ("smash-exr-attr-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

TEST(ExrAttributes, RoundTripBesideTheDescription) {
    Framebuffer fb(8, 4, 64);
    ExrOptions o;
    o.depth = true;
    o.description = "phong 8x4";
    o.attributes = {{"smashRender", "scene=phong frame=3 size=8x4"}, {"smashVersion", "0.1.0"}, {"empty", ""}};
    const std::string path = scratch("round_trip.exr");
    write_exr(path, fb, o);
    const ExrImage img = read_exr(path);
    EXPECT_EQ(img.description, "phong 8x4");
    EXPECT_EQ(img.attributes, o.attributes);  // and nothing else: "smash" is the description
    std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

TEST(ExrAttributes, NoneWrittenNoneRead) {
    Framebuffer fb(4, 4, 64);
    const std::string path = scratch("none.exr");
    write_exr(path, fb, {});
    EXPECT_TRUE(read_exr(path).attributes.empty());
    std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

TEST(ExrAttributes, RefusesNamesTheHeaderOwnsAndBadNames) {
    Framebuffer fb(4, 4, 64);
    const std::string path = scratch("refused.exr");
    for (const std::string& name :
         std::vector<std::string>{"compression", "dataWindow", "channels", "smash", "", std::string(32, 'a')}) {
        ExrOptions o;
        o.attributes[name] = "x";
        try {
            write_exr(path, fb, o);
            ADD_FAILURE() << "'" << name << "' was written";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("pick another name"), std::string::npos) << e.what();
        }
        EXPECT_FALSE(std::filesystem::exists(path)) << name;
    }
    ExrOptions ok;
    ok.attributes[std::string(31, 'a')] = "x";  // the longest name every reader takes
    write_exr(path, fb, ok);
    EXPECT_EQ(read_exr(path).attributes.at(std::string(31, 'a')), "x");
    std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

}  // namespace
