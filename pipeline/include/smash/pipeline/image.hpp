// Image files beside EXR: PNG previews of a framebuffer and PNG/EXR images loaded as textures.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "smash/frontend/texture.hpp"
#include "smash/pipeline/framebuffer.hpp"

namespace smash::pipeline {

// RGBA floats, rows in file order (the first row first).
struct Image {
    int width = 0, height = 0;
    std::vector<float> rgba;
};

// The largest image read_image (and read_exr) accept: 2^26 pixels (8192 x 8192, 1 GiB as RGBA
// floats), so that a file declaring a huge size fails before anything that size is allocated.
inline constexpr size_t max_image_pixels = size_t(1) << 26;

// PNG (8- or 16-bit, grey, grey+alpha, RGB or RGBA; values / max, no sRGB decoding) or EXR (R, G,
// B and A, or Y read as grey), by the path's extension. Throws smash::Error naming the path and
// the cause, also for a declared size over max_image_pixels or more than the file's bytes can
// hold, before allocating it.
Image read_image(const std::string& path);

// A tone-mapped 8-bit sRGB PNG of the framebuffer's colour: c * exposure, then x / (1 + x) per
// channel when `reinhard` (else clamped to [0, 1]), alpha kept. Encoded in memory, then written
// with write_file_atomically (the previous file stays whole on any failure), top row first as
// viewers expect. Throws smash::Error.
void write_png_preview(const std::string& path, const Framebuffer& fb, float exposure = 1.0f, bool reinhard = true);

// Loads an image file into a 2D texture: the file's first row becomes t = 0 (as glTexImage2D
// does with rows in memory order), channels beyond the texture's are dropped.
template <int C>
void load_texture(SmTexture2D<C>& texture, const std::string& path) {
    const Image img = read_image(path);
    std::vector<float> texels(static_cast<size_t>(img.width) * img.height * C);
    for (size_t i = 0; i < static_cast<size_t>(img.width) * img.height; ++i)
        for (int c = 0; c < C; ++c) texels[i * C + c] = img.rgba[4 * i + c];
    texture.load(texels.data(), img.width, img.height);
}

}  // namespace smash::pipeline
