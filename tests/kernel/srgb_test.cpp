// SmTexture::load_srgb: 8-bit sRGB colour decoded to linear light before MIP levels are built and
// lookups filter, alpha kept linear, 8-bit linear storage refused. Expected values from the sRGB
// formula written out here and from published table values (188 -> 0.5029).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <smash/smash.hpp>

using namespace smash;

namespace {

double srgb(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

// tex(u, 0.5) at MIP `level`, by a compiled kernel.
std::vector<float> sample(const SmTexture2D<4>& tex, float u, float level) {
    SmShader s = SmBeginShader(0, "srgb_load_sample");
    {
        SmInputTexCoord2f uv;
        SmOutputColor4f c;
        c = tex(uv, level);
    }
    SmEndShader();
    ShaderKernel k = s.compile();
    const UniformSnapshot snapshot = k.uniforms();
    float us[] = {u}, vs[] = {0.5f}, out_c[4][1];
    const float* in[] = {us, vs};
    float* out[] = {out_c[0], out_c[1], out_c[2], out_c[3]};
    k.run(in, out, 1, snapshot.data());
    return {out_c[0][0], out_c[1][0], out_c[2][0], out_c[3][0]};
}

SmSampler float_mips() { return SmSampler::with(Wrap::Clamp, Filter::Linear, MipFilter::Linear, TexelFormat::Float32); }

}  // namespace

TEST(SrgbLoad, DecodesColourKeepsAlphaLinear) {
    EXPECT_NEAR(srgb_to_linear(188 / 255.0), 0.5028865, 5e-8);
    EXPECT_NEAR(srgb_to_linear(10 / 255.0), 0.0030353, 5e-8);
    SmTexture2D<4> tex("srgb_load_decode", float_mips());
    const uint8_t texels[] = {188, 128, 10, 188, 188, 128, 10, 188};  // two equal texels: any lookup reads them
    tex.load_srgb(texels, 2, 1);
    const std::vector<float> c = sample(tex, 0.3f, 0.0f);
    EXPECT_NEAR(c[0], srgb(188 / 255.0), 1e-7);
    EXPECT_NEAR(c[0], 0.5029, 5e-5);
    EXPECT_NEAR(c[1], srgb(128 / 255.0), 1e-7);
    EXPECT_NEAR(c[2], srgb(10 / 255.0), 1e-7);
    EXPECT_NEAR(c[3], 188 / 255.0, 1e-7);  // alpha: not decoded
}

TEST(SrgbLoad, MipLevelsAndFilteringInLinearLight) {
    // Black and white average to linear 0.5 (what load() of the bytes gives too); sRGB 188 and
    // black to 0.2514, where averaging the bytes would give 94 -> 0.1119 after decoding.
    SmTexture2D<4> bw("srgb_load_bw", float_mips());
    const uint8_t black_white[] = {0, 0, 0, 0, 255, 255, 255, 255};
    bw.load_srgb(black_white, 2, 1);
    const std::vector<float> half = sample(bw, 0.5f, 1.0f);
    for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(half[c], 0.5f) << c;

    SmTexture2D<4> gb("srgb_load_gb", float_mips());
    const uint8_t grey_black[] = {188, 188, 188, 255, 0, 0, 0, 255};
    gb.load_srgb(grey_black, 2, 1);
    const double mid = srgb(188 / 255.0) / 2;
    for (float level : {1.0f, 0.0f}) {  // level 1: the average; level 0 at u = 0.5: halfway between the texels
        const std::vector<float> c = sample(gb, 0.5f, level);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], mid, 1e-6) << level << " " << k;
        EXPECT_NEAR(c[0], 0.25144, 1e-5);
        EXPECT_FLOAT_EQ(c[3], 1.0f);
    }
    // The same bytes as data: their values average.
    SmTexture2D<4> data("srgb_load_data", float_mips());
    data.load(grey_black, 2, 1);
    EXPECT_NEAR(sample(data, 0.5f, 1.0f)[0], 94 / 255.0, 1e-6);
}

TEST(SrgbLoad, EightBitLinearStorageAndBadSizesAreRefused) {
    SmTexture2D<4> bytes("srgb_load_unorm8",
                         SmSampler::with(Wrap::Clamp, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8));
    const uint8_t texels[] = {1, 1, 1, 255};
    try {
        bytes.load_srgb(texels, 1, 1);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("texture 'srgb_load_unorm8'"), std::string::npos) << m;
        EXPECT_NE(m.find("TexelFormat::Float32"), std::string::npos) << m;
    }
    SmTexture2D<4> tex("srgb_load_sizes", float_mips());
    try {
        tex.load_srgb(texels, 0, 1);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("is not a valid size"), std::string::npos) << e.what();
    }
    EXPECT_THROW(tex.load_srgb(nullptr, 1, 1), Error);
}
