// Colour in linear light: PNG samples decoded from sRGB (or the file's gAMA) before textures
// filter and build MIP levels, data read as stored on request, previews encoded back to sRGB.
// Expected values come from the sRGB formula written out here and from published table values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <smash/pipeline/pipeline.hpp>
#include <smash/smash.hpp>

#include "pipeline/png_bytes.hpp"
#include "pipeline/scratch_dir.hpp"

using namespace smash;
using namespace smash::pipeline;
using smash::test::gama_chunk;
using smash::test::png_bytes;
using smash::test::ScratchDir;
namespace fs = std::filesystem;

namespace {

// IEC 61966-2-1's decoding, in double.
double srgb(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

struct Srgb : ScratchDir {
    Srgb() : ScratchDir("smash-srgb-test-") {}
    // One 8-bit RGBA pixel with the given chunks before the data.
    std::string pixel(const std::string& name, const std::string& rgba,
                      const std::vector<std::pair<std::string, std::string>>& chunks = {}) {
        return file(name, png_bytes(1, 1, 8, 6, std::string(1, '\0') + rgba, chunks));
    }
};

// Samples `tex` at (u, 0.5) and the explicit MIP `level` with a compiled kernel: the channels.
template <int C>
std::vector<float> sample(const SmTexture2D<C>& tex, float u, float level) {
    SmShader s = SmBeginShader(0, "srgb_sample");
    {
        SmInputTexCoord2f uv;
        SmOutputColor3f c;
        c = tex(uv, level);
    }
    SmEndShader();
    ShaderKernel k = s.compile();
    const UniformSnapshot snapshot = k.uniforms();
    float us[] = {u}, vs[] = {0.5f}, r[1], g[1], b[1];
    const float* in[] = {us, vs};
    float* out[] = {r, g, b};
    k.run(in, out, 1, snapshot.data());
    return {r[0], g[0], b[0]};
}

SmSampler float_mips() { return SmSampler::with(Wrap::Clamp, Filter::Linear, MipFilter::Linear, TexelFormat::Float32); }

}  // namespace

TEST(SrgbCurve, KnownValues) {
    // Published 8-bit sRGB to linear values (the exact formula's, to 7 digits).
    EXPECT_NEAR(srgb_to_linear(188 / 255.0), 0.5028865, 5e-8);
    EXPECT_NEAR(srgb_to_linear(128 / 255.0), 0.2158605, 5e-8);
    EXPECT_NEAR(srgb_to_linear(10 / 255.0), 0.0030353, 5e-8);  // the linear segment, below 0.04045
    EXPECT_NEAR(srgb_to_linear(1 / 255.0), 0.0003035, 5e-8);
    EXPECT_EQ(srgb_to_linear(0.0), 0.0);
    EXPECT_EQ(srgb_to_linear(1.0), 1.0);
    for (int v = 0; v <= 255; ++v) EXPECT_DOUBLE_EQ(srgb_to_linear(v / 255.0), srgb(v / 255.0)) << v;
}

TEST_F(Srgb, UntaggedEightBitColourIsSrgbAndAlphaStaysLinear) {
    const std::string path = pixel("untagged.png", "\xbc\x80\x0a\x80");  // 188, 128, 10, alpha 128
    const Image img = read_image(path);
    EXPECT_EQ(img.transfer, ImageTransfer::Srgb);
    EXPECT_FLOAT_EQ(img.rgba[0], float(srgb(188 / 255.0)));
    EXPECT_NEAR(img.rgba[0], 0.5029, 5e-5);
    EXPECT_FLOAT_EQ(img.rgba[1], float(srgb(128 / 255.0)));
    EXPECT_FLOAT_EQ(img.rgba[2], float(srgb(10 / 255.0)));
    EXPECT_FLOAT_EQ(img.rgba[3], 128 / 255.0f);
    // Data: as stored.
    const Image data = read_image(path, ImageEncoding::Linear);
    EXPECT_EQ(data.transfer, ImageTransfer::Linear);
    EXPECT_EQ(data.rgba, (std::vector<float>{188 / 255.0f, 128 / 255.0f, 10 / 255.0f, 128 / 255.0f}));
}

TEST_F(Srgb, ChunksSayHowToDecode) {
    const std::string rgba = "\xbc\x80\x0a\xff";
    const std::string intent(1, '\0');  // sRGB chunk: perceptual rendering intent
    struct Case {
        const char* name;
        std::vector<std::pair<std::string, std::string>> chunks;
        ImageEncoding encoding;
        ImageTransfer transfer;
        double (*decode)(double);
    };
    const Case cases[] = {
        {"srgb", {{"sRGB", intent}}, ImageEncoding::FromFile, ImageTransfer::Srgb, srgb},
        {"gama1",
         {{"gAMA", gama_chunk(1.0)}},
         ImageEncoding::FromFile,
         ImageTransfer::Linear,
         [](double v) { return v; }},
        {"gama045",
         {{"gAMA", gama_chunk(0.45455)}},
         ImageEncoding::FromFile,
         ImageTransfer::Gamma,
         [](double v) { return std::pow(v, 1 / 0.45455); }},
        {"gama05",
         {{"gAMA", gama_chunk(0.5)}},
         ImageEncoding::FromFile,
         ImageTransfer::Gamma,
         [](double v) { return v * v; }},
        // sRGB overrides gAMA (the PNG specification's rule).
        {"srgb_gama",
         {{"sRGB", intent}, {"gAMA", gama_chunk(0.45455)}},
         ImageEncoding::FromFile,
         ImageTransfer::Srgb,
         srgb},
        // The explicit options win over the chunks.
        {"gama1_forced", {{"gAMA", gama_chunk(1.0)}}, ImageEncoding::Srgb, ImageTransfer::Srgb, srgb},
        {"srgb_data", {{"sRGB", intent}}, ImageEncoding::Linear, ImageTransfer::Linear, [](double v) { return v; }},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const Image img = read_image(pixel(std::string(c.name) + ".png", rgba, c.chunks), c.encoding);
        EXPECT_EQ(img.transfer, c.transfer);
        EXPECT_FLOAT_EQ(img.rgba[0], float(c.decode(188 / 255.0)));
        EXPECT_FLOAT_EQ(img.rgba[1], float(c.decode(128 / 255.0)));
        EXPECT_FLOAT_EQ(img.rgba[2], float(c.decode(10 / 255.0)));
        EXPECT_EQ(img.rgba[3], 1.0f);
    }
}

TEST_F(Srgb, SixteenBitFilesAreLinearUnlessTagged) {
    // 16-bit RGB (no alpha: opaque added), big-endian samples 0x8000, 0x4000, 0xffff.
    const std::string raw = std::string(1, '\0') + std::string("\x80\x00\x40\x00\xff\xff", 6);
    const Image untagged = read_image(file("16.png", png_bytes(1, 1, 16, 2, raw)));
    EXPECT_EQ(untagged.transfer, ImageTransfer::Linear);
    EXPECT_EQ(untagged.rgba, (std::vector<float>{32768 / 65535.0f, 16384 / 65535.0f, 1.0f, 1.0f}));
    const Image tagged = read_image(file("16s.png", png_bytes(1, 1, 16, 2, raw, {{"sRGB", std::string(1, '\0')}})));
    EXPECT_EQ(tagged.transfer, ImageTransfer::Srgb);
    EXPECT_FLOAT_EQ(tagged.rgba[0], float(srgb(32768 / 65535.0)));
    EXPECT_FLOAT_EQ(tagged.rgba[1], float(srgb(16384 / 65535.0)));
    EXPECT_EQ(tagged.rgba[2], 1.0f);
    // 16-bit RGBA: colour as stored, not premultiplied by alpha (libpng's simplified API gives
    // premultiplied values for its linear formats: white at alpha 0x8000 read as 0.5).
    const std::string rgba = std::string(1, '\0') + std::string("\xff\xff\xff\xff\xff\xff\x80\x00", 8);
    const Image straight = read_image(file("16a.png", png_bytes(1, 1, 16, 6, rgba)));
    EXPECT_EQ(straight.rgba, (std::vector<float>{1.0f, 1.0f, 1.0f, 32768 / 65535.0f}));
}

TEST_F(Srgb, GreyIsDecodedInEveryChannel) {
    const Image img = read_image(file("grey.png", png_bytes(2, 1, 8, 0, std::string("\0\xbc\x00", 3))));
    EXPECT_EQ(img.transfer, ImageTransfer::Srgb);
    for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(img.rgba[c], float(srgb(188 / 255.0))) << c;
        EXPECT_EQ(img.rgba[4 + c], 0.0f) << c;
    }
    EXPECT_EQ(img.rgba[3], 1.0f);
}

TEST_F(Srgb, ExrIsLinearAndSrgbDecodingOfItIsRefused) {
    Framebuffer fb(2, 1, 4);
    const float clear[4] = {0.5f, 0.25f, 2.0f, 1.0f};
    fb.clear(true, true, clear, 1.0f);
    for (int t = 0; t < fb.tiles(); ++t) fb.resolve_tile(t);
    const std::string path = (dir / "linear.exr").string();
    ExrOptions o;
    o.half = false;
    write_exr(path, fb, o);
    const Image img = read_image(path);
    EXPECT_EQ(img.transfer, ImageTransfer::Linear);
    EXPECT_EQ(img.rgba[0], 0.5f);
    try {
        (void)read_image(path, ImageEncoding::Srgb);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("EXR files hold linear values"), std::string::npos) << e.what();
    }
}

TEST_F(Srgb, MipLevelsAverageInLinearLight) {
    // Black and white: linear 0 and 1, so level 1 is 0.5 (0.214 if the bytes were averaged
    // to 128 and then decoded).
    SmTexture2D<3> bw("srgb_black_white", float_mips());
    load_texture(bw, file("bw.png", png_bytes(2, 1, 8, 2, std::string("\0\0\0\0\xff\xff\xff", 7))));
    for (float v : sample(bw, 0.5f, 1.0f)) EXPECT_FLOAT_EQ(v, 0.5f);
    // sRGB 188 beside black: level 1 is half of 0.5029 (0.1119, sRGB 94, if averaged as bytes).
    SmTexture2D<3> grey("srgb_grey_black", float_mips());
    const std::string path = file("gb.png", png_bytes(2, 1, 8, 2, std::string("\0\xbc\xbc\xbc\0\0\0", 7)));
    load_texture(grey, path);
    for (float v : sample(grey, 0.5f, 1.0f)) EXPECT_NEAR(v, srgb(188 / 255.0) / 2, 1e-6);
    for (float v : sample(grey, 0.5f, 1.0f)) EXPECT_NEAR(v, 0.25144, 1e-5);
    // Filtering in linear light too: level 0 halfway between the two texels' centres.
    for (float v : sample(grey, 0.5f, 0.0f)) EXPECT_NEAR(v, srgb(188 / 255.0) / 2, 1e-6);
    for (float v : sample(grey, 0.25f, 0.0f)) EXPECT_NEAR(v, srgb(188 / 255.0), 1e-6);
    // The same file as data: the stored values average.
    SmTexture2D<3> data("srgb_as_data", float_mips());
    load_texture(data, path, ImageEncoding::Linear);
    for (float v : sample(data, 0.5f, 1.0f)) EXPECT_NEAR(v, 94 / 255.0, 1e-6);
}

TEST_F(Srgb, DecodedColourInEightBitLinearStorageIsRefused) {
    const std::string path = file("c.png", png_bytes(2, 1, 8, 2, std::string("\0\x01\x01\x01\xbc\xbc\xbc", 7)));
    SmTexture2D<3> bytes("srgb_unorm8",
                         SmSampler::with(Wrap::Clamp, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8));
    try {
        load_texture(bytes, path);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("load_texture('" + path + "')"), std::string::npos) << m;
        EXPECT_NE(m.find("texture 'srgb_unorm8'"), std::string::npos) << m;
        EXPECT_NE(m.find("TexelFormat::Float32"), std::string::npos) << m;
        EXPECT_NE(m.find("ImageEncoding::Linear"), std::string::npos) << m;
    }
    // Data in 8-bit storage is fine: its bytes are what the texture stores.
    load_texture(bytes, path, ImageEncoding::Linear);
    EXPECT_NEAR(sample(bytes, 0.75f, 0.0f)[0], 188 / 255.0, 1e-6);
}

TEST_F(Srgb, PreviewsAreEncodedToSrgb) {
    // Linear 0.5 is sRGB 0.7354, byte 188; linear 0.2158605 is byte 128; 0.0030353 byte 10.
    Framebuffer fb(3, 1, 4);
    const float clear[4] = {0, 0, 0, 1};
    fb.clear(true, true, clear, 1.0f);
    for (int t = 0; t < fb.tiles(); ++t) fb.resolve_tile(t);
    const float linear[3] = {0.5f, 0.2158605f, 0.0030353f};
    for (int x = 0; x < 3; ++x)
        for (int c = 0; c < 3; ++c) fb.color(x, 0)[c] = linear[x];
    const std::string path = (dir / "preview.png").string();
    write_png_preview(path, fb, 1.0f, Tonemap::None);
    const Image stored = read_image(path, ImageEncoding::Linear);
    const float bytes[3] = {188, 128, 10};
    for (int x = 0; x < 3; ++x) EXPECT_EQ(stored.rgba[4 * x], bytes[x] / 255.0f) << x;
    // Read back as colour, the preview gives the linear values within the 8-bit step there.
    const Image colour = read_image(path);
    EXPECT_EQ(colour.transfer, ImageTransfer::Srgb);
    for (int x = 0; x < 3; ++x) {
        const double step = srgb((bytes[x] + 0.5) / 255.0) - srgb((bytes[x] - 0.5) / 255.0);
        EXPECT_NEAR(colour.rgba[4 * x], linear[x], step / 2) << x;
    }
}
