// Textures: host objects holding texels (with MIP levels built on upload) that shaders read with
// `[]`, as the paper shows (phong_kd[u], hf_p[m][vv]). A texture a shader uses is bound with it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "smash/frontend/operators.hpp"
#include "smash/ir/texture.hpp"

namespace smash {

using ir::Filter;
using ir::MipFilter;
using ir::TexelFormat;
using ir::Wrap;

// Sampler state and storage format, fixed when the texture is made (kernels are specialised on
// them). Unorm8 stores RGBA as 8-bit values (loaded floats are rounded to v / 255, and so is
// every MIP level): a quarter of the memory, and one gather per texel in the kernel.
struct SmSampler {
    Wrap wrap[3] = {Wrap::Repeat, Wrap::Repeat, Wrap::Repeat};
    Filter filter = Filter::Linear;
    MipFilter mip = MipFilter::Linear;
    TexelFormat format = TexelFormat::Float32;

    static SmSampler with(Wrap w, Filter f = Filter::Linear, MipFilter m = MipFilter::Linear,
                          TexelFormat format = TexelFormat::Float32) {
        return {{w, w, w}, f, m, format};
    }
};

// The sRGB curve's decoding (IEC 61966-2-1) of an encoded value v in [0, 1], in double:
// v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055)^2.4.
double srgb_to_linear(double v);

namespace detail {

uint32_t texture_create(ir::TextureKind kind, int channels, const SmSampler& sampler, const char* name);
void texture_destroy(uint32_t id);
// Texels: `channels` floats per texel, x fastest, then y, then z (for cube maps z is the face,
// +X -X +Y -Y +Z -Z). Builds the MIP chain when the sampler uses one.
void texture_load(uint32_t id, int width, int height, int depth, const float* texels);
// The same from `channels` bytes per texel, each read as byte / 255 (a Unorm8 texture stores
// them as they are, with no float copy).
void texture_load_unorm8(uint32_t id, int width, int height, int depth, const uint8_t* texels);
// A node sampling texture `id` at `coord` (`width` components), in the current shader: in a
// fragment shader at the level its derivatives give, elsewhere at level 0; or at `level`.
Handle sample_texture(uint32_t id, Handle coord, int width);
Handle sample_texture_at(uint32_t id, Handle coord, Handle level);
// The current upload's descriptor, sharing ownership of the upload: it stays valid (and its
// texels alive) after the texture is reloaded or destroyed, until the last holder lets go.
std::shared_ptr<const ir::TextureData> texture_descriptor(uint32_t id, const std::string& shader);
// The bytes of texels of every upload still alive, current or held by a uniform snapshot.
size_t texture_upload_bytes();
// The live textures named `name` (shader files bind by name).
std::vector<uint32_t> texture_find(const std::string& name);
// A live texture's sampler and name (smash::Error for a destroyed one).
SmSampler texture_sampler(uint32_t id);
std::string texture_name(uint32_t id);
// Loads 8-bit sRGB-encoded texels decoded to linear floats (channel 3 of 4, alpha, as v / 255).
void texture_load_srgb8(uint32_t id, int channels, int width, int height, int depth, const uint8_t* texels);
float half_to_float(uint16_t h);

class TextureBase {
public:
    TextureBase(ir::TextureKind kind, int channels, const SmSampler& s, const char* name)
        : id_(texture_create(kind, channels, s, name)) {}
    ~TextureBase() {
        if (id_) texture_destroy(id_);
    }
    TextureBase(const TextureBase&) = delete;
    TextureBase& operator=(const TextureBase&) = delete;
    TextureBase(TextureBase&& o) noexcept : id_(o.id_) { o.id_ = 0; }
    uint32_t id() const { return id_; }

protected:
    uint32_t id_;
};

}  // namespace detail

// A texture with C channels. 1D, 2D and 3D textures take coordinates in [0, 1) per axis (wrapped
// by the sampler); cube maps take an unnormalised direction. Lookups return C-component Colors.
// In fragment shaders a MIP-mapped lookup picks its level from the coordinate's screen-space
// derivatives (the pipeline makes them exact per pixel, ir::analytic_derivatives; a kernel run on
// its own takes them over 2x2 quads of lanes); elsewhere it reads level 0.
template <ir::TextureKind Kind, int C>
class SmTexture : public detail::TextureBase {
    static_assert(C >= 1 && C <= 4, "smash: textures have 1 to 4 channels");

public:
    static constexpr int coord_dim = Kind == ir::TextureKind::Tex1D ? 1 : Kind == ir::TextureKind::Tex2D ? 2 : 3;

    explicit SmTexture(const char* name = nullptr, const SmSampler& sampler = {})
        : TextureBase(Kind, C, sampler, name) {}
    explicit SmTexture(const SmSampler& sampler) : TextureBase(Kind, C, sampler, nullptr) {}

    // Texels from host arrays: float, 8-bit (read as value / 255) or half (IEEE binary16 bits).
    // Sizes: width (1D), width x height (2D), width x height x depth (3D), face size (cube: six
    // faces of size x size, in +X -X +Y -Y +Z -Z order).
    // (A cube map's height defaults to its face size.)
    void load(const float* texels, int width, int height = 1, int depth = 1) {
        cube_sizes(width, height, depth);
        detail::texture_load(id_, width, height, depth, texels);
    }
    void load(const uint8_t* texels, int width, int height = 1, int depth = 1) {
        cube_sizes(width, height, depth);
        detail::texture_load_unorm8(id_, width, height, depth, texels);
    }
    // 8-bit colour encoded with the sRGB curve (photographs, painted colour maps, PNG/JPEG colour
    // as decoded by an image library): decoded to linear light, v <= 0.04045 ? v / 12.92 :
    // ((v + 0.055) / 1.055)^2.4 of v = byte / 255, before the MIP levels are built, so levels
    // average and lookups filter in linear light (as GL's SRGB8_ALPHA8 textures). The fourth
    // channel of a 4-channel texture is alpha and stays byte / 255. Data (normal, roughness,
    // height maps, masks) is not colour: load it with load(). Needs Float32 storage (Unorm8
    // would round the linear values to 8 bits: sRGB 1/255 is 0.0003), else smash::Error.
    void load_srgb(const uint8_t* texels, int width, int height = 1, int depth = 1) {
        cube_sizes(width, height, depth);
        detail::texture_load_srgb8(id_, C, width, height, depth, texels);
    }
    void load_half(const uint16_t* texels, int width, int height = 1, int depth = 1) {
        cube_sizes(width, height, depth);
        std::vector<float> f(count(width, height, depth));
        for (size_t i = 0; i < f.size(); ++i) f[i] = detail::half_to_float(texels[i]);
        load(f.data(), width, height, depth);
    }

    // The lookup: tex[u].
    template <detail::ShaderValue V>
    SmExpr<SmKind::Color, C> operator[](const V& coord) const {
        static_assert(V::dim == coord_dim, "smash: the texture coordinate has the wrong number of components "
                                           "(1D: 1, 2D: 2, 3D and cube: 3)");
        return SmExpr<SmKind::Color, C>(detail::sample_texture(id_, coord.handle(), coord_dim));
    }

    // A lookup at an explicit MIP level (fractional levels blend, for trilinear textures), in
    // any stage: tex(u, level).
    // clang-format 14 misformats requires-clauses (fixed in 15): the regions marked off are kept as written.
    // clang-format off
    template <detail::ShaderValue V, class L>
        requires(detail::ShaderValue<L> || detail::Number<L>)
    SmExpr<SmKind::Color, C> operator()(const V& coord, const L& level) const {
        static_assert(V::dim == coord_dim, "smash: the texture coordinate has the wrong number of components "
                                           "(1D: 1, 2D: 2, 3D and cube: 3)");
        static_assert(detail::part_dim<L>() == 1, "smash: a MIP level is one number");
        return SmExpr<SmKind::Color, C>(detail::sample_texture_at(id_, coord.handle(), detail::handle_of(level)));
    }
    // clang-format on

private:
    // A cube map: six square faces.
    static void cube_sizes(int width, int& height, int& depth) {
        if constexpr (Kind == ir::TextureKind::Cube) {
            if (height == 1) height = width;
            depth = 6;
        }
    }
    static size_t count(int w, int h, int d) { return static_cast<size_t>(w) * h * d * C; }
};

template <int C = 4>
using SmTexture1D = SmTexture<ir::TextureKind::Tex1D, C>;
template <int C = 4>
using SmTexture2D = SmTexture<ir::TextureKind::Tex2D, C>;
template <int C = 4>
using SmTexture3D = SmTexture<ir::TextureKind::Tex3D, C>;
template <int C = 4>
using SmTextureCube = SmTexture<ir::TextureKind::Cube, C>;

// An array of textures indexed by host ints: the paper's hf_mat[m][u] inside a host loop.
template <class Texture>
class SmTextureArray {
public:
    // With a name, item i is named "name[i]" (shader files bind textures by name).
    explicit SmTextureArray(size_t n, const SmSampler& sampler = {}, const char* name = nullptr) {
        items_.reserve(n);
        for (size_t i = 0; i < n; ++i)
            if (name) items_.emplace_back((std::string(name) + "[" + std::to_string(i) + "]").c_str(), sampler);
            else items_.emplace_back(sampler);
    }
    Texture& operator[](size_t i) { return items_.at(i); }
    const Texture& operator[](size_t i) const { return items_.at(i); }
    size_t size() const { return items_.size(); }

private:
    std::vector<Texture> items_;
};

namespace detail {
// The periodic noise texture for units without noise support (SmShader::with_noise_in_textures).
inline constexpr int noise_texture_size = 64;
inline constexpr int noise_texture_period = 8;
const SmTexture3D<1>& noise_texture();
}  // namespace detail

// ---- Noise: Perlin's improved noise and turbulence, built into the kernels (no texture).

// noise(p): Ken Perlin's 2002 improved noise of a 1- to 3-component point (missing components
// are 0), or its 4D extension for a 4-component point (ir::reference_noise4, range about
// [-0.8, 0.8]); in [-1, 1], period 256 per axis. The lattice cell and fraction are exact in float
// and the interpolation runs in double in the accurate tier (within 2^-23 of the reference: the
// corner gradients' dot products round in float first, 1.44 * 2^-24 measured), in float in the
// fast tier (within 2^-18; 2.1e-6 measured). Floats at |p| >= 2^23 have no fraction left: there
// the noise of the (integer) point is 0.
template <detail::ShaderValue V>
SmExpr<SmKind::Param, 1> noise(const V& p) {
    static_assert(V::dim >= 1 && V::dim <= 4, "smash: noise takes a 1- to 4-component point");
    return SmExpr<SmKind::Param, 1>(detail::make_node(ir::Op::Noise, {}, {p.handle()}));
}

namespace detail {
// Octave i >= 1 of a fractal (absolute false) or turbulence: alpha * g(noise(2^i p)), an
// ir::Op::Octave that a fragment program band-limits (SmShader::set_band_limit).
template <class Alpha, ShaderValue V>
SmExpr<SmKind::Param, 1> octave(const Alpha& alpha, const V& p, int i, bool absolute) {
    const float imm[4] = {static_cast<float>(1u << i), absolute ? 1.0f : 0.0f,
                          absolute ? static_cast<float>(ir::noise_abs_mean[V::dim]) : 0.0f, 0.0f};
    return SmExpr<SmKind::Param, 1>(make_node(ir::Op::Octave, ir::Type::f32(1), {p.handle(), handle_of(alpha)}, imm));
}
}  // namespace detail

// fractal(alpha, p) = sum_i alpha[i] * noise(2^i p): fractal (fBm) noise, unrolled over the host
// array of weights (attributes, so they can change between draws). In a fragment shader the
// octaves above the pixel's frequency fade out (docs/precision.md, "Band-limited noise") unless
// the shader's set_band_limit(false).
template <class Alphas, detail::ShaderValue V>
SmExpr<SmKind::Param, 1> fractal(const Alphas& alpha, const V& p) {
    static_assert(V::dim >= 1 && V::dim <= 4, "smash: noise takes a 1- to 4-component point");
    SmExpr<SmKind::Param, 1> sum = alpha[0] * noise(p);
    for (size_t i = 1; i < alpha.size(); ++i) sum = sum + detail::octave(alpha[i], p, int(i), false);
    return sum;
}

// turbulence(alpha, p) = sum_i alpha[i] * |noise(2^i p)| (the paper's section 7), unrolled and
// band-limited likewise; a faded octave tends to alpha[i] times the mean of |noise|.
template <class Alphas, detail::ShaderValue V>
SmExpr<SmKind::Param, 1> turbulence(const Alphas& alpha, const V& p) {
    static_assert(V::dim >= 1 && V::dim <= 4, "smash: noise takes a 1- to 4-component point");
    SmExpr<SmKind::Param, 1> sum = alpha[0] * abs(noise(p));
    for (size_t i = 1; i < alpha.size(); ++i) sum = sum + detail::octave(alpha[i], p, int(i), true);
    return sum;
}

}  // namespace smash
