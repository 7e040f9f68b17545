// Band-limited turbulence through the pipeline: octaves above the pixel's frequency are faded and,
// where no lane of a step keeps them, skipped and counted (Stats::octaves_skipped); the opt-out
// (SmShader::set_band_limit(false)) and a footprint too small to fade anything give the frame of
// the plain sum, bit for bit.
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "pipeline_helpers.hpp"

using namespace smash;
using namespace smash::pipeline;
using namespace smash::test;

namespace {

const std::vector<V> square = {at_window(0, 0, 0, 0, 0, 0, 0, 32, 32),   at_window(32, 0, 0, 1, 0, 0, 0, 32, 32),
                               at_window(32, 32, 0, 1, 1, 0, 0, 32, 32), at_window(0, 0, 0, 0, 0, 0, 0, 32, 32),
                               at_window(32, 32, 0, 1, 1, 0, 0, 32, 32), at_window(0, 32, 0, 0, 1, 0, 0, 32, 32)};

SmAttributeArrayParam1f& alphas() {
    static SmAttributeArrayParam1f a = [] {
        SmAttributeArrayParam1f a(4, "band_alpha");
        for (int i = 0; i < 4; ++i) a[i] = 0.8f * std::pow(0.5f, float(i));
        return a;
    }();
    return a;
}

// Colour: turbulence of the texture coordinate times `scale` (a footprint of scale / 32 noise
// units per pixel in the 32x32 window); `plain`: the sum written out as turbulence() was before
// octaves were ops.
SmShader turbulence_shader(double scale, bool plain) {
    // clang-format off
    SmShader f = SmBeginShader(1, plain ? "turbulence_plain" : "turbulence_ops"); {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor4f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        SmRegPoint3f p = SmRegPoint3f(t.x() * scale, t.y() * scale, 0.25);
        SmRegParam1f u = 0.0;
        if (plain) {
            auto& alpha = alphas();
            u = alpha[0] * abs(noise(p)) + alpha[1] * abs(noise(p * 2.0)) + alpha[2] * abs(noise(p * 4.0)) +
                alpha[3] * abs(noise(p * 8.0));
        } else {
            u = turbulence(alphas(), p);
        }
        c = SmColor4f(u, t.x(), 0, 1);
        oz = z;
        oxy = xy;
    } SmEndShader();
    // clang-format on
    return f;
}

std::vector<float> frame(const SmShader& fragment, int threads, Stats* stats = nullptr) {
    auto ctx = make_context(32, 32, threads, 16);
    ctx.bind(pass_vertex_shader());
    ctx.bind(fragment);
    draw(ctx, square);
    if (stats) *stats = ctx.stats();
    return copy_of(ctx.framebuffer().color());
}

}  // namespace

TEST(BandLimit, PixelsWiderThanTheOctavesSkipThemAndCountThem) {
    const SmShader s = turbulence_shader(250.3, false);  // 7.8 noise units per pixel (not on the lattice)
    ASSERT_TRUE(s.band_limit());
    Stats st;
    const std::vector<float> limited = frame(s, 1, &st);
    EXPECT_EQ(st.fragments_shaded, 32u * 32u);
    EXPECT_EQ(st.octaves_skipped, 3u * 32u * 32u) << "octaves 1-3 of every pixel";
    EXPECT_NE(to_string(st).find("octaves_skipped 3072\n"), std::string::npos) << to_string(st);
    // What is left: the first octave plus the faded ones' means.
    const SmShader plain = turbulence_shader(250.3, true);
    const std::vector<float> whole = frame(plain, 1);
    double mean_limited = 0, mean_whole = 0;
    for (size_t i = 0; i < limited.size(); i += 4) {
        ASSERT_TRUE(std::isfinite(limited[i]));
        mean_limited += limited[i], mean_whole += whole[i];
    }
    EXPECT_NE(mean_limited, mean_whole);
    EXPECT_NEAR(mean_limited / 1024, mean_whole / 1024, 0.05) << "faded octaves keep the sum's mean";
    EXPECT_TRUE(same_bits(frame(s, 2), limited)) << "the same bits on 2 threads";
}

TEST(BandLimit, OptOutAndFineFootprintsGiveThePlainSumBitForBit) {
    for (double scale : {256.0, 0.32}) {
        SCOPED_TRACE("scale " + std::to_string(scale));
        const std::vector<float> whole = frame(turbulence_shader(scale, true), 1);
        SmShader off = turbulence_shader(scale, false);
        off.set_band_limit(false);
        EXPECT_FALSE(off.band_limit());
        Stats st;
        EXPECT_TRUE(same_bits(frame(off, 1, &st), whole)) << "set_band_limit(false): the plain sum";
        EXPECT_EQ(st.octaves_skipped, 0u);
    }
    // 0.01 noise units per pixel: every weight is 1, and w * g + (1 - w) * m is g exactly.
    Stats st;
    EXPECT_TRUE(same_bits(frame(turbulence_shader(0.32, false), 1, &st), frame(turbulence_shader(0.32, true), 1)));
    EXPECT_EQ(st.octaves_skipped, 0u);
}

TEST(BandLimit, SettingNeedsAFinishedShader) {
    SmShader s = SmBeginShader(1, "unfinished");
    EXPECT_THROW(s.set_band_limit(false), Error);
    {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor4f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        c = SmColor4f(t.x(), 0, 0, 1);
        oz = z;
        oxy = xy;
    }
    SmEndShader();
    EXPECT_NO_THROW(s.set_band_limit(false));
}

// Shader files carry the setting (format 3): a loaded opted-out shader draws the plain sum, a
// loaded band-limited one the band-limited frame.
TEST(BandLimit, ShaderFilesCarryTheSetting) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("smash-band-limit-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    for (bool on : {false, true}) {
        SmShader s = turbulence_shader(250.3, false);
        s.set_band_limit(on);
        const std::string path = (dir / (on ? "on.smsh" : "off.smsh")).string();
        s.save(path);
        const SmShader loaded = SmShader::load(path);
        EXPECT_EQ(loaded.band_limit(), on);
        Stats st;
        EXPECT_TRUE(same_bits(frame(loaded, 1, &st), frame(on ? s : turbulence_shader(250.3, true), 1)));
        EXPECT_EQ(st.octaves_skipped, on ? 3u * 32u * 32u : 0u);
    }
    std::filesystem::remove_all(dir);
}
