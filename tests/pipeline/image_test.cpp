// PNG previews and image files loaded as textures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <smash/pipeline/pipeline.hpp>
#include <smash/smash.hpp>

using namespace smash;
using namespace smash::pipeline;

TEST(Image, PngPreviewRoundTripsThroughTheReader) {
    Framebuffer fb(7, 5, 4);
    const float clear[4] = {0, 0, 0, 0};
    fb.clear(true, true, clear, 1.0f);
    for (int t = 0; t < fb.tiles(); ++t) fb.resolve_tile(t);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) {
            float* c = fb.color(x, y);
            c[0] = x / 6.0f, c[1] = y / 4.0f, c[2] = 0.5f, c[3] = 1.0f;
        }
    const std::string path = (std::filesystem::temp_directory_path() / "smash_preview_test.png").string();
    write_png_preview(path, fb, 1.0f, Tonemap::None);
    const Image img = read_image(path, ImageEncoding::Linear);  // the stored bytes
    ASSERT_EQ(img.width, 7);
    ASSERT_EQ(img.height, 5);
    // Top row first in the file: framebuffer row 4. sRGB-encoded 8 bits.
    auto srgb = [](float x) { return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1 / 2.4f) - 0.055f; };
    for (int x = 0; x < 7; ++x) {
        EXPECT_NEAR(img.rgba[4 * x + 0], srgb(x / 6.0f), 0.5 / 255 + 1e-6);
        EXPECT_NEAR(img.rgba[4 * x + 1], srgb(1.0f), 0.5 / 255 + 1e-6);
        EXPECT_EQ(img.rgba[4 * x + 3], 1.0f);
    }
    std::filesystem::remove(path);
    EXPECT_THROW(write_png_preview("/nonexistent-dir/x.png", fb), Error);
    EXPECT_THROW(read_image("/nonexistent-dir/x.png"), Error);
    EXPECT_THROW(read_image("picture.bmp"), Error);
}

// Each curve after the exposure, against its formula in double, on values from 0 to far past
// white, and +inf, NaN and negatives (black); 1e38 times the exposure overflows to +inf in float,
// which every curve takes to white.
TEST(Image, PngPreviewTonemapsAfterTheExposure) {
    const float values[] = {0, 0.01f, 0.18f, 0.5f, 1, 2, 8, 1000, 3e38f, INFINITY, NAN, -1};
    constexpr int n = int(sizeof values / sizeof values[0]);
    Framebuffer fb(n, 1, 4);
    const float clear[4] = {0, 0, 0, 0};
    fb.clear(true, true, clear, 1.0f);
    for (int t = 0; t < fb.tiles(); ++t) fb.resolve_tile(t);
    for (int x = 0; x < n; ++x) {
        float* c = fb.color(x, 0);
        c[0] = c[1] = c[2] = values[x], c[3] = 1;
    }
    auto srgb = [](double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055; };
    const std::string path = (std::filesystem::temp_directory_path() / "smash_tonemap_test.png").string();
    for (const Tonemap t : {Tonemap::None, Tonemap::Reinhard, Tonemap::Aces}) {
        const double exposure = 1.5;
        write_png_preview(path, fb, float(exposure), t);
        const Image img = read_image(path, ImageEncoding::Linear);
        for (int x = 0; x < n; ++x) {
            // Non-finite colour reads 0 (black), like negative colour.
            const double v = std::isfinite(values[x]) ? std::max(0.0, values[x] * exposure) : 0;
            const bool overflows = std::isinf(float(v));
            const double m = overflows            ? 1.0
                             : t == Tonemap::None ? std::min(v, 1.0)
                             : t == Tonemap::Reinhard
                                 ? v / (1 + v)
                                 : std::min(v * (2.51 * v + 0.03) / (v * (2.43 * v + 0.59) + 0.14), 1.0);
            EXPECT_NEAR(img.rgba[4 * x], srgb(m), 0.5 / 255 + 1e-5) << "curve " << int(t) << ", value " << values[x];
        }
    }
    std::filesystem::remove(path);
}

TEST(Image, ExrAndPngFilesLoadAsTextures) {
    Framebuffer fb(4, 2, 4);
    const float clear[4] = {0, 0, 0, 0};
    fb.clear(true, true, clear, 1.0f);
    for (int t = 0; t < fb.tiles(); ++t) fb.resolve_tile(t);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            float* c = fb.color(x, y);
            c[0] = 0.25f * x, c[1] = 0.5f * y, c[2] = 2.0f, c[3] = 1.0f;  // HDR blue survives EXR
        }
    const std::string path = (std::filesystem::temp_directory_path() / "smash_texture_test.exr").string();
    ExrOptions o;
    o.half = false;
    write_exr(path, fb, o);
    SmTexture2D<3> tex("from_exr", SmSampler::with(Wrap::Clamp, Filter::Nearest, MipFilter::None));
    load_texture(tex, path);
    SmShader s = SmBeginShader(0, "exr_texture");
    {
        SmInputTexCoord2f uv;
        SmOutputColor3f c;
        c = tex[uv];
    }
    SmEndShader();
    ShaderKernel k = s.compile();
    const UniformSnapshot u = k.uniforms();
    // The file's first row (the framebuffer's top row, y = 1) is t = 0.
    float us[] = {0.125f, 0.875f}, vs[] = {0.25f, 0.75f}, r[2], g[2], b[2];
    const float* in[] = {us, vs};
    float* out[] = {r, g, b};
    k.run(in, out, 2, u.data());
    EXPECT_EQ(r[0], 0.0f);
    EXPECT_EQ(g[0], 0.5f);  // top row: y = 1
    EXPECT_EQ(b[0], 2.0f);
    EXPECT_EQ(r[1], 0.75f);
    EXPECT_EQ(g[1], 0.0f);
    std::filesystem::remove(path);
}
