// Texture uploads: what an upload holds (its MIP chain and no more) and the Unorm8 chain against
// the rounded float chain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <smash/frontend/texture.hpp>

using namespace smash;

// An upload holds its MIP chain and no more: 256^2 float RGBA with 9 levels below the first is
// exactly (65536 + 16384 + ... + 1) texels of 16 bytes (the chain's room is reserved once, before
// the first level is written).
TEST(TextureUpload, HoldsExactlyItsMipChain) {
    using namespace smash;
    const size_t before = detail::texture_upload_bytes();
    {
        SmTexture2D<4> t("exact_chain",
                         SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Float32));
        std::vector<float> texels(256 * 256 * 4, 0.5f);
        t.load(texels.data(), 256, 256);
        size_t chain = 0;
        for (int s = 256; s >= 1; s /= 2) chain += size_t(s) * s;
        EXPECT_EQ(detail::texture_upload_bytes() - before, chain * 16);
    }
    EXPECT_EQ(detail::texture_upload_bytes(), before);
}

namespace {

// The Unorm8 chain as the float path defines it, written out here: floats rounded to k / 255,
// each level the box average (in double) of the rounded level below, rounded again. Returns
// every level's texels as bytes, 4 per texel, level after level.
std::vector<uint8_t> rounded_float_chain(const std::vector<float>& level0, int channels, int w, int h, int z,
                                         bool cube) {
    auto round8 = [](float v) { return std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f; };
    std::vector<float> chain(size_t(w) * h * z * 4, 0.0f);
    for (size_t i = 0; i < size_t(w) * h * z; ++i)
        for (int c = 0; c < channels; ++c) chain[4 * i + c] = round8(level0[i * channels + c]);
    size_t src = 0;
    while (!(w == 1 && h == 1 && (cube || z == 1))) {
        const int nw = std::max(1, w / 2), nh = std::max(1, h / 2), nz = cube ? z : std::max(1, z / 2);
        const int sx = w > 1 ? 2 : 1, sy = h > 1 ? 2 : 1, sz = !cube && z > 1 ? 2 : 1;
        const size_t dst = chain.size() / 4;
        chain.resize(chain.size() + size_t(nw) * nh * nz * 4, 0.0f);
        for (int k = 0; k < nz; ++k)
            for (int y = 0; y < nh; ++y)
                for (int x = 0; x < nw; ++x)
                    for (int c = 0; c < 4; ++c) {
                        double sum = 0;
                        for (int dz = 0; dz < sz; ++dz)
                            for (int dy = 0; dy < sy; ++dy)
                                for (int dx = 0; dx < sx; ++dx)
                                    sum += chain[4 * (src + (size_t(cube ? k : sz * k + dz) * h + sy * y + dy) * w +
                                                      sx * x + dx) +
                                                 c];
                        chain[4 * (dst + (size_t(k) * nh + y) * nw + x) + c] =
                            round8(float(sum * (1.0f / float(sx * sy * sz))));
                    }
        src = dst, w = nw, h = nh, z = nz;
    }
    std::vector<uint8_t> bytes(chain.size());
    for (size_t i = 0; i < chain.size(); ++i) bytes[i] = uint8_t(std::lround(chain[i] * 255.0f));
    return bytes;
}

// The stored chain of texture `id`, 4 bytes per texel.
std::vector<uint8_t> stored_bytes(uint32_t id) {
    const auto d = detail::texture_descriptor(id, "test");
    const size_t n = size_t(d->offset[d->levels - 1]) +
                     size_t(d->width[d->levels - 1]) * d->height[d->levels - 1] * d->depth[d->levels - 1];
    const auto* w = static_cast<const uint32_t*>(d->texels);
    std::vector<uint8_t> out(4 * n);
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 4; ++c) out[4 * i + c] = uint8_t(w[i] >> (8 * c));
    return out;
}

template <ir::TextureKind K, int C>
void expect_rounded_chain(const char* name, int w, int h, int z, uint32_t seed) {
    const bool cube = K == ir::TextureKind::Cube;
    SmTexture<K, C> from_floats((std::string(name) + "_f").c_str(),
                                SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8));
    SmTexture<K, C> from_bytes((std::string(name) + "_b").c_str(),
                               SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8));
    const size_t n = size_t(w) * h * z * C;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(-0.2f, 1.2f);  // clamped both ends
    std::vector<float> floats(n);
    std::vector<uint8_t> bytes(n);
    for (size_t i = 0; i < n; ++i) {
        bytes[i] = uint8_t(rng() & 255);
        // Every fourth value a byte's exact k / 255 or a tie (k + 0.5) / 255 between two.
        floats[i] = i % 4 == 0   ? float(bytes[i]) / 255.0f
                    : i % 4 == 1 ? (float(bytes[i] % 255) + 0.5f) / 255.0f
                                 : d(rng);
    }
    from_floats.load(floats.data(), w, h, z);  // a cube: w x w faces, 6 of them
    from_bytes.load(bytes.data(), w, h, z);
    EXPECT_EQ(stored_bytes(from_floats.id()), rounded_float_chain(floats, C, w, h, z, cube)) << name << " from floats";
    std::vector<float> as_floats(n);
    for (size_t i = 0; i < n; ++i) as_floats[i] = float(bytes[i]) / 255.0f;
    EXPECT_EQ(stored_bytes(from_bytes.id()), rounded_float_chain(as_floats, C, w, h, z, cube)) << name << " from bytes";
}

}  // namespace

// Unorm8 textures are built as bytes (no float copy) and hold exactly the bytes that rounding
// the float chain level by level gives, for float and byte texels, every kind, odd sizes.
TEST(TextureUpload, Unorm8ChainIsTheRoundedFloatChain) {
    expect_rounded_chain<ir::TextureKind::Tex1D, 1>("u8_1d", 77, 1, 1, 1);
    expect_rounded_chain<ir::TextureKind::Tex2D, 3>("u8_2d", 45, 19, 1, 2);
    expect_rounded_chain<ir::TextureKind::Tex2D, 4>("u8_2d4", 64, 64, 1, 3);
    expect_rounded_chain<ir::TextureKind::Tex3D, 2>("u8_3d", 9, 6, 5, 4);
    expect_rounded_chain<ir::TextureKind::Cube, 4>("u8_cube", 8, 8, 6, 5);
    // A byte b loads as b / 255 would: every byte value, both ways, the same stored byte.
    SmTexture1D<1> f("u8_all_f", SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::None, TexelFormat::Unorm8));
    SmTexture1D<1> b("u8_all_b", SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::None, TexelFormat::Unorm8));
    std::vector<float> fv(256);
    std::vector<uint8_t> bv(256);
    for (int k = 0; k < 256; ++k) fv[k] = float(k) / 255.0f, bv[k] = uint8_t(k);
    f.load(fv.data(), 256);
    b.load(bv.data(), 256);
    const std::vector<uint8_t> stored = stored_bytes(b.id());
    EXPECT_EQ(stored_bytes(f.id()), stored);
    for (int k = 0; k < 256; ++k) ASSERT_EQ(stored[4 * k], k);
}

// A Unorm8 upload holds one word per texel of its chain and the readable word after it: no
// float copy of the texels stays (or, on these machines, is first touched at all).
TEST(TextureUpload, Unorm8HoldsOnlyItsWords) {
    const size_t before = detail::texture_upload_bytes();
    {
        SmTexture2D<3> t("u8_words",
                         SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8));
        std::vector<uint8_t> texels(256 * 256 * 3, 200);
        t.load(texels.data(), 256, 256);
        size_t chain = 0;
        for (int s = 256; s >= 1; s /= 2) chain += size_t(s) * s;
        EXPECT_EQ(detail::texture_upload_bytes() - before, (chain + 1) * 4);
    }
    EXPECT_EQ(detail::texture_upload_bytes(), before);
}

// Small uploads share huge-page slabs: uploads made, replaced and destroyed in turn, past many
// slabs' worth, each hold their own texels (the rounded chain of what they loaded) and free their
// bytes, and a descriptor kept past its texture's reload keeps the old texels.
TEST(TextureUpload, SmallUploadsShareSlabsAndKeepTheirTexels) {
    const size_t before = detail::texture_upload_bytes();
    const SmSampler u8 = SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8);
    const SmSampler f32 = SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Float32);
    auto bytes_of = [](int w, int h, uint32_t seed) {
        std::vector<uint8_t> b(size_t(w) * h * 3);
        std::mt19937 rng(seed);
        for (uint8_t& v : b) v = uint8_t(rng() & 255);
        return b;
    };
    auto expected = [](const std::vector<uint8_t>& b, int w, int h) {
        std::vector<float> f(b.size());
        for (size_t i = 0; i < b.size(); ++i) f[i] = float(b[i]) / 255.0f;
        return rounded_float_chain(f, 3, w, h, 1, false);
    };
    {
        std::vector<std::unique_ptr<SmTexture2D<3>>> kept;
        std::vector<std::vector<uint8_t>> kept_chain;
        SmTexture2D<3> churn("slab_churn", u8);
        std::shared_ptr<const ir::TextureData> old;
        std::vector<uint8_t> old_chain;
        SmTexture2D<4> floats("slab_floats", f32);  // Float32 chains share the slabs too
        std::vector<float> fv(48 * 48 * 4, 0.25f);
        for (int i = 0; i < 60; ++i) {                             // ~5 MB in all: several slabs
            const int w = 96 + 8 * (i % 5), h = 64 + 4 * (i % 3);  // 20-36 KB chains
            const std::vector<uint8_t> b = bytes_of(w, h, uint32_t(i));
            churn.load(b.data(), w, h);
            if (i == 3) old = detail::texture_descriptor(churn.id(), "test"), old_chain = expected(b, w, h);
            if (i % 4 == 0) {
                kept.push_back(std::make_unique<SmTexture2D<3>>(("slab_kept_" + std::to_string(i)).c_str(), u8));
                const std::vector<uint8_t> k = bytes_of(128, 128, uint32_t(1000 + i));
                kept.back()->load(k.data(), 128, 128);
                kept_chain.push_back(expected(k, 128, 128));
            }
            floats.load(fv.data(), 48, 48);
            ASSERT_EQ(stored_bytes(churn.id()), expected(b, w, h)) << "upload " << i;
        }
        for (size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(stored_bytes(kept[k]->id()), kept_chain[k]) << "kept " << k;
        const auto* w = static_cast<const uint32_t*>(old->texels);
        for (size_t i = 0; i < old_chain.size() / 4; ++i)
            ASSERT_EQ(w[i], uint32_t(old_chain[4 * i]) | uint32_t(old_chain[4 * i + 1]) << 8 |
                                uint32_t(old_chain[4 * i + 2]) << 16)
                << "texel " << i << " of the replaced upload";
        old.reset();
    }
    EXPECT_EQ(detail::texture_upload_bytes(), before);
}
