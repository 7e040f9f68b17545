// Image files beside EXR: PNG previews of a framebuffer and PNG/EXR images loaded as textures.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "smash/frontend/texture.hpp"
#include "smash/pipeline/framebuffer.hpp"

namespace smash::pipeline {

// How read_image turns a PNG's samples into floats. Colour textures are filtered and MIP-mapped
// in linear light, so their samples are decoded from the file's transfer function first; data
// (normal, roughness, height maps, masks) must be read as stored. Alpha is always sample / max.
enum class ImageEncoding {
    // Colour, decoded as the file says: an sRGB chunk (or an iCCP profile libpng recognises as
    // sRGB's) gives the sRGB curve; else a gAMA chunk of gamma g gives sample^(1/g); a file with
    // neither is sRGB if it has 8-bit samples (what PNG and the web assume of untagged images),
    // linear if it has 16-bit ones (as libpng assumes).
    FromFile,
    // Colour on the sRGB curve whatever the file's chunks say (for files tagged wrongly).
    Srgb,
    // Data: sample / max, whatever the file's chunks say.
    Linear,
};

// The transfer function read_image decoded an image's colour channels with.
enum class ImageTransfer {
    Linear,  // sample / max (EXR files, ImageEncoding::Linear, 16-bit untagged PNGs, gAMA 1)
    Srgb,    // the sRGB curve: v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055)^2.4
    Gamma,   // v^Image::exponent, from a gAMA chunk (exponent = 1 / gamma)
};

// RGBA floats, rows in file order (the first row first); colour in linear light as decoded.
struct Image {
    int width = 0, height = 0;
    std::vector<float> rgba;
    ImageTransfer transfer = ImageTransfer::Linear;
    double exponent = 1.0;  // for ImageTransfer::Gamma
};

// The largest image read_image (and read_exr) accept: 2^26 pixels (8192 x 8192, 1 GiB as RGBA
// floats), so that a file declaring a huge size fails before anything that size is allocated.
inline constexpr size_t max_image_pixels = size_t(1) << 26;

// PNG (1- to 16-bit, grey, grey+alpha, palette, RGB or RGBA, interlaced or not; colour decoded
// as `encoding` says) or EXR (R, G, B and A, or Y read as grey; linear floats as stored, so
// ImageEncoding::Srgb is refused), by the path's extension. Throws smash::Error naming the path
// and the cause, also for a declared size over max_image_pixels or more than the file's bytes can
// hold, before allocating it.
Image read_image(const std::string& path, ImageEncoding encoding = ImageEncoding::FromFile);

// How a preview maps linear colour x (after the exposure) to [0, 1] before the sRGB encoding.
enum class Tonemap : uint8_t {
    None,      // clamped to [0, 1]
    Reinhard,  // x / (1 + x)
    Aces,      // Narkowicz's fit of the ACES filmic curve, x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), clamped
};

// A tone-mapped 8-bit sRGB PNG of the framebuffer's colour: c * exposure, then `tonemap` per
// channel, alpha kept; non-finite and negative values read 0. Encoded in memory, then written
// with write_file_atomically (the previous file stays whole on any failure), top row first as
// viewers expect. Throws smash::Error.
void write_png_preview(const std::string& path, const Framebuffer& fb, float exposure = 1.0f,
                       Tonemap tonemap = Tonemap::Reinhard);

// Refuses (smash::Error) a decoded colour image for a texture stored as 8-bit linear texels.
void check_texture_storage(const std::string& path, const Image& img, const smash::detail::TextureBase& texture);

// Loads an image file into a 2D texture: the file's first row becomes t = 0 (as glTexImage2D
// does with rows in memory order), channels beyond the texture's are dropped. Colour is decoded
// to linear light (ImageEncoding::FromFile) before the texture builds its MIP levels and filters,
// so levels average and lookups blend in linear light; pass ImageEncoding::Linear for data. A
// decoded image needs a Float32 texture: Unorm8 storage would round linear values to 8 bits
// (sRGB 1/255 is linear 0.0003, which rounds to 0), and is refused with smash::Error.
template <int C>
void load_texture(SmTexture2D<C>& texture, const std::string& path, ImageEncoding encoding = ImageEncoding::FromFile) {
    const Image img = read_image(path, encoding);
    check_texture_storage(path, img, texture);
    std::vector<float> texels(static_cast<size_t>(img.width) * img.height * C);
    for (size_t i = 0; i < static_cast<size_t>(img.width) * img.height; ++i)
        for (int c = 0; c < C; ++c) texels[i * C + c] = img.rgba[4 * i + c];
    texture.load(texels.data(), img.width, img.height);
}

}  // namespace smash::pipeline
