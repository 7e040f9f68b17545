// Image files that declare more than they hold, or colour smash cannot take: hand-made PNG and
// EXR bytes (written here, so every field is the test's choice), read under an address-space
// limit where a wrong read would allocate the declared size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>

#include <smash/pipeline/pipeline.hpp>
#include <smash/smash.hpp>

#include "pipeline/child_process.hpp"
#include "pipeline/png_bytes.hpp"
#include "pipeline/scratch_dir.hpp"

using namespace smash;
using namespace smash::pipeline;
using smash::test::in_child;
using smash::test::png_declaring;
using smash::test::ScratchDir;
namespace fs = std::filesystem;

namespace {

void put32(std::string& s, uint32_t v) {
    for (int i = 0; i < 4; ++i) s += char(v >> (8 * i));
}
void put64(std::string& s, uint64_t v) {
    for (int i = 0; i < 8; ++i) s += char(v >> (8 * i));
}

// An uncompressed scan-line EXR of float channels (names sorted, as the format stores them);
// `rows` of them present (fewer than h: truncated), every value `value(channel, x, y)`.
std::string exr(
    int w, int h, std::vector<std::string> channels, int rows = -1,
    float (*value)(int, int, int) = [](int c, int x, int y) { return float(c + 10 * x + 100 * y); }) {
    std::sort(channels.begin(), channels.end());
    if (rows < 0) rows = h;
    std::string f;
    put32(f, 20000630), put32(f, 2);
    auto attribute = [&](const char* name, const char* type, const std::string& v) {
        f += name, f += '\0', f += type, f += '\0';
        put32(f, uint32_t(v.size()));
        f += v;
    };
    std::string list;
    for (const std::string& c : channels) {
        list += c, list += '\0';
        put32(list, 2);  // FLOAT
        put32(list, 0);  // pLinear, reserved
        put32(list, 1), put32(list, 1);
    }
    list += '\0';
    std::string box;
    put32(box, 0), put32(box, 0), put32(box, uint32_t(w - 1)), put32(box, uint32_t(h - 1));
    std::string one, centre;
    const float unit = 1.0f, zero = 0.0f;
    one.append(reinterpret_cast<const char*>(&unit), 4);
    centre.append(reinterpret_cast<const char*>(&zero), 4).append(reinterpret_cast<const char*>(&zero), 4);
    attribute("channels", "chlist", list);
    attribute("compression", "compression", std::string(1, '\0'));
    attribute("dataWindow", "box2i", box);
    attribute("displayWindow", "box2i", box);
    attribute("lineOrder", "lineOrder", std::string(1, '\0'));
    attribute("pixelAspectRatio", "float", one);
    attribute("screenWindowCenter", "v2f", centre);
    attribute("screenWindowWidth", "float", one);
    f += '\0';
    const size_t line = 8 + 4 * channels.size() * size_t(w);
    const size_t table = f.size();
    for (int y = 0; y < h; ++y) put64(f, table + 8 * size_t(h) + line * size_t(y));
    for (int y = 0; y < rows; ++y) {
        put32(f, uint32_t(y)), put32(f, uint32_t(line - 8));
        for (size_t c = 0; c < channels.size(); ++c)
            for (int x = 0; x < w; ++x) {
                const float v = value(int(c), x, y);
                f.append(reinterpret_cast<const char*>(&v), 4);
            }
    }
    return f;
}

struct ImageRead : ScratchDir {
    ImageRead() : ScratchDir("smash-image-read-test-") {}
    // read_image in a child that may allocate at most 256 MiB more than it holds now.
    std::string read_limited(const std::string& path) {
        return in_child(RLIMIT_AS, smash::test::address_space_in_use() + (rlim_t(256) << 20),
                        [&] { (void)read_image(path); });
    }
    std::string error(const std::string& path) {
        try {
            (void)read_image(path);
        } catch (const Error& e) {
            return e.what();
        }
        return "no error";
    }
};

}  // namespace

TEST_F(ImageRead, HandMadeFilesReadBack) {
    const Image png =
        read_image(file("ok.png", png_declaring(1, 1, std::string("\0\x10\x20\x30\xff", 5))), ImageEncoding::Linear);
    EXPECT_EQ(png.rgba, (std::vector<float>{16 / 255.0f, 32 / 255.0f, 48 / 255.0f, 1.0f}));
    const Image e = read_image(file("ok.exr", exr(3, 2, {"R", "G", "B", "A"})));
    ASSERT_EQ(e.width, 3);
    // Channels sorted: A=0, B=1, G=2, R=3; the first row first.
    EXPECT_EQ(e.rgba[4 * 4 + 0], 3 + 10 + 100);
    EXPECT_EQ(e.rgba[4 * 4 + 3], 0 + 10 + 100);
}

TEST_F(ImageRead, PngsDeclaringHugeSizesFailBeforeAllocating) {
    for (auto [w, h] :
         {std::pair<uint32_t, uint32_t>{16384, 16384}, {65535, 65535}, {1000000, 1000000}, {20000, 3000}}) {
        const std::string name = std::to_string(w) + "x" + std::to_string(h) + ".png";
        const std::string path = file(name, png_declaring(w, h, std::string(1, '\0')));
        SCOPED_TRACE(name + ", " + std::to_string(fs::file_size(path)) + " bytes");
        const std::string verdict = read_limited(path);
        EXPECT_EQ(verdict.rfind("Error: read_image('" + path + "')", 0), 0u) << verdict;
        EXPECT_NE(verdict.find("declares " + std::to_string(w) + " x " + std::to_string(h)), std::string::npos)
            << verdict;
    }
    EXPECT_EQ(fs::file_size(dir / "16384x16384.png"), 69u);
}

TEST_F(ImageRead, ExrsDeclaringMoreThanTheyHoldFailBeforeAllocating) {
    // Over the limit; under it but uncompressed pixels missing from the file.
    for (auto [w, h] : {std::pair<int, int>{20000, 20000}, {4000, 4000}}) {
        const std::string name = std::to_string(w) + "x" + std::to_string(h) + ".exr";
        const std::string path = file(name, exr(w, h, {"R", "G", "B"}, 1));
        SCOPED_TRACE(name + ", " + std::to_string(fs::file_size(path)) + " bytes");
        const std::string verdict = read_limited(path);
        EXPECT_EQ(verdict.rfind("Error: cannot read EXR '" + path + "'", 0), 0u) << verdict;
        EXPECT_NE(verdict.find("declares " + std::to_string(w) + " x " + std::to_string(h)), std::string::npos)
            << verdict;
    }
}

TEST_F(ImageRead, ExrLuminanceIsGreyAndOtherChannelsAreRefusedByName) {
    const Image y = read_image(file("y.exr", exr(2, 2, {"Y", "A"}, -1, [](int c, int x, int t) {
                                        return c == 0 ? 0.5f : float(1 + x + 2 * t);  // A, then Y
                                    })));
    ASSERT_EQ(y.rgba.size(), 16u);
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(y.rgba[4 * i + 0], float(1 + i)) << i;
        EXPECT_EQ(y.rgba[4 * i + 1], float(1 + i)) << i;
        EXPECT_EQ(y.rgba[4 * i + 2], float(1 + i)) << i;
        EXPECT_EQ(y.rgba[4 * i + 3], 0.5f) << i;
    }
    const ExrImage z = read_exr(file("yz.exr", exr(2, 1, {"Y", "Z"})));
    EXPECT_EQ(z.depth.size(), 2u);
    EXPECT_EQ(z.rgba[4], z.rgba[5]);

    const std::pair<std::vector<std::string>, const char*> refused[] = {
        {{"Y", "RY", "BY"}, "BY, RY, Y"},
        {{"diffuse.R", "diffuse.G", "diffuse.B"}, "diffuse.B, diffuse.G, diffuse.R"},
        {{"Z"}, "channels: Z"},
    };
    for (const auto& [channels, listed] : refused) {
        const std::string path = file(channels[0] + ".exr", exr(2, 2, channels));
        const std::string e = error(path);
        EXPECT_EQ(e.rfind("cannot read EXR '" + path + "'", 0), 0u) << e;
        EXPECT_NE(e.find(listed), std::string::npos) << e;
    }
}
