#include "smash/pipeline/image.hpp"

#include <algorithm>
#include <cmath>

#include <png.h>

#include "smash/atomic_file.hpp"
#include "smash/error.hpp"
#include "smash/pipeline/exr.hpp"

namespace smash::pipeline {

namespace {

// A PNG file read whole: 8192 x 8192 RGBA at 16 bits, stored, is 512 MiB.
constexpr size_t max_png_file_bytes = size_t(1) << 30;

bool ends_with(const std::string& s, const std::string& suffix) {
    if (s.size() < suffix.size()) return false;
    std::string tail = s.substr(s.size() - suffix.size());
    std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
    return tail == suffix;
}

// The fewest bytes a PNG of w x h pixels can take: each row is a filter byte and at least one bit
// per pixel (1-bit grey or palette), deflate shrinks at most 1032 times, and the signature and
// the IHDR, IDAT and IEND chunks take 57 bytes.
double min_png_bytes(double w, double h) { return h * (1 + std::ceil(w / 8)) / 1032 + 57; }

Image read_png(const std::string& path) {
    // Whole into memory (bounded): its size is then the size checked, not a later one.
    const std::string file = read_file(path, "PNG image", max_png_file_bytes);
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&png, file.data(), file.size()))
        throw Error("read_image('" + path + "'): " + png.message + "; give the path of a readable PNG file");
    const std::string size = std::to_string(png.width) + " x " + std::to_string(png.height);
    if (double(png.width) * png.height > double(max_image_pixels)) {
        png_image_free(&png);
        throw Error("read_image('" + path + "'): it declares " + size + " pixels, more than the limit of " +
                    std::to_string(max_image_pixels) + "; scale it down");
    }
    if (double(file.size()) < min_png_bytes(png.width, png.height)) {
        png_image_free(&png);
        throw Error("read_image('" + path + "'): it declares " + size + " pixels but holds only " +
                    std::to_string(file.size()) + " bytes, fewer than any PNG of that size; the file is truncated "
                    "or damaged");
    }
    // 16-bit files keep 16 bits (PNG_FORMAT_LINEAR_* reads them without gamma processing); 8-bit
    // files are read as stored bytes.
    const bool sixteen = (png.format & PNG_FORMAT_FLAG_LINEAR) != 0;
    Image img;
    img.width = static_cast<int>(png.width);
    img.height = static_cast<int>(png.height);
    img.rgba.resize(static_cast<size_t>(img.width) * img.height * 4);
    if (sixteen) {
        png.format = PNG_FORMAT_LINEAR_RGB_ALPHA;
        std::vector<uint16_t> words(PNG_IMAGE_SIZE(png) / 2);
        if (!png_image_finish_read(&png, nullptr, words.data(), 0, nullptr))
            throw Error("read_image('" + path + "'): " + png.message);
        for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = words[i] / 65535.0f;
    } else {
        png.format = PNG_FORMAT_RGBA;
        std::vector<uint8_t> bytes(PNG_IMAGE_SIZE(png));
        if (!png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr))
            throw Error("read_image('" + path + "'): " + png.message);
        for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = bytes[i] / 255.0f;
    }
    return img;
}

}  // namespace

Image read_image(const std::string& path) {
    if (ends_with(path, ".png")) return read_png(path);
    if (ends_with(path, ".exr")) {
        ExrImage e = read_exr(path);
        Image img;
        img.width = e.width;
        img.height = e.height;
        img.rgba.resize(e.rgba.size());
        // read_exr gives the bottom row first; files list the top row first.
        for (int y = 0; y < e.height; ++y)
            std::copy_n(&e.rgba[4 * static_cast<size_t>(e.height - 1 - y) * e.width], 4 * e.width,
                        &img.rgba[4 * static_cast<size_t>(y) * e.width]);
        return img;
    }
    throw Error("read_image('" + path + "'): unknown image type; smash reads .png and .exr files");
}

void write_png_preview(const std::string& path, const Framebuffer& fb, float exposure, bool reinhard) {
    const int w = fb.width(), h = fb.height();
    std::vector<uint8_t> bytes(static_cast<size_t>(w) * h * 4);
    auto encode = [&](float c) {
        float x = std::isfinite(c) ? std::max(c * exposure, 0.0f) : 0.0f;
        x = reinhard ? x / (1.0f + x) : std::min(x, 1.0f);
        const float s = x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
        return static_cast<uint8_t>(std::lround(std::clamp(s, 0.0f, 1.0f) * 255.0f));
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float* c = fb.color(x, h - 1 - y);  // top row first
            uint8_t* o = &bytes[4 * (static_cast<size_t>(y) * w + x)];
            for (int k = 0; k < 3; ++k) o[k] = encode(c[k]);
            o[3] = static_cast<uint8_t>(std::lround(std::clamp(std::isfinite(c[3]) ? c[3] : 0.0f, 0.0f, 1.0f) * 255.0f));
        }
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(w);
    png.height = static_cast<png_uint_32>(h);
    png.format = PNG_FORMAT_RGBA;
    // Encoded in memory (PNG_IMAGE_PNG_SIZE_MAX bounds the compressed size), then written whole.
    std::string file(PNG_IMAGE_PNG_SIZE_MAX(png), '\0');
    png_alloc_size_t used = file.size();
    if (!png_image_write_to_memory(&png, file.data(), &used, 0, bytes.data(), 0, nullptr))
        throw Error("write_png_preview('" + path + "'): " + png.message);
    file.resize(used);
    write_file_atomically(path, file, "PNG preview");
}

}  // namespace smash::pipeline
