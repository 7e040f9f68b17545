#include "smash/pipeline/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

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

// libpng's state for one read: the file in memory, where reading has got to, and the first
// error's message (libpng reports errors through a callback that must not return).
struct PngSource {
    const std::string* file = nullptr;
    size_t offset = 0;
    std::string error;
    bool from_libpng = false;     // the error is libpng's (else one of ours, with its own advice)
    std::vector<uint8_t> pixels;  // RGBA, 8 or 16 bits (big-endian) a sample
    std::vector<png_bytep> rows;
};

void png_read_bytes(png_structp png, png_bytep out, png_size_t n) {
    auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
    if (n > src->file->size() - src->offset) png_error(png, "the file ends inside the image data (truncated?)");
    std::memcpy(out, src->file->data() + src->offset, n);
    src->offset += n;
}

[[noreturn]] void png_on_error(png_structp png, png_const_charp message) {
    auto* src = static_cast<PngSource*>(png_get_error_ptr(png));
    if (src->error.empty()) src->error = message, src->from_libpng = true;
    png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}  // e.g. a bad CRC in an ancillary chunk: skipped

// The colour decoding of one sample value in [0, 1].
struct Transfer {
    ImageTransfer kind = ImageTransfer::Linear;
    double exponent = 1.0;
    double operator()(double v) const {
        switch (kind) {
        case ImageTransfer::Srgb: return srgb_to_linear(v);
        case ImageTransfer::Gamma: return std::pow(v, exponent);
        case ImageTransfer::Linear: break;
        }
        return v;
    }
};

std::string declared_size(png_structp png, png_infop info) {
    return std::to_string(png_get_image_width(png, info)) + " x " + std::to_string(png_get_image_height(png, info));
}

// Decodes the whole file into `src.pixels` (RGBA, 8 or 16 bits) and says which transfer the
// file's chunks give. Everything with a destructor lives in `src`, made before setjmp: a libpng
// error longjmps back here and the function returns the message.
std::string decode_png(PngSource& src, int& width, int& height, int& depth, ImageTransfer& tagged, double& file_gamma) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &src, png_on_error, png_on_warning);
    if (!png) return "out of memory";
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
        return src.error.empty() ? "out of memory" : src.error;
    }
    png_set_read_fn(png, &src, png_read_bytes);
    png_read_info(png, info);
    width = static_cast<int>(std::min<png_uint_32>(png_get_image_width(png, info), 1u << 30));
    height = static_cast<int>(std::min<png_uint_32>(png_get_image_height(png, info), 1u << 30));
    depth = png_get_bit_depth(png, info) == 16 ? 16 : 8;
    // (No object with a destructor may be made in this frame from here on: png_error longjmps.)
    if (double(png_get_image_width(png, info)) * png_get_image_height(png, info) > double(max_image_pixels)) {
        src.error = "it declares " + declared_size(png, info) + " pixels, more than the limit of " +
                    std::to_string(max_image_pixels) + "; scale it down";
        png_error(png, "size");
    }
    if (double(src.file->size()) < min_png_bytes(width, height)) {
        src.error = "it declares " + declared_size(png, info) + " pixels but holds only " +
                    std::to_string(src.file->size()) +
                    " bytes, fewer than any PNG of that size; the file is "
                    "truncated or damaged";
        png_error(png, "size");
    }
    // The chunks before the image data: sRGB wins over gAMA, as the PNG specification says.
    double gamma = 0;
    if (png_get_valid(png, info, PNG_INFO_sRGB)) tagged = ImageTransfer::Srgb;
    else if (png_get_gAMA(png, info, &gamma) && gamma > 0) tagged = ImageTransfer::Gamma, file_gamma = gamma;
    else tagged = depth == 8 ? ImageTransfer::Srgb : ImageTransfer::Linear;  // untagged
    // To RGBA of 8 or 16 bits, samples as stored: palettes and 1-4 bit grey expanded, tRNS to
    // alpha, grey to RGB, opaque alpha added; no gamma transform of libpng's own.
    const int type = png_get_color_type(png, info);
    png_set_expand(png);
    if (!(type & PNG_COLOR_MASK_COLOR)) png_set_gray_to_rgb(png);
    if (!(type & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_filler(png, depth == 16 ? 0xffff : 0xff, PNG_FILLER_AFTER);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    const size_t row_bytes = png_get_rowbytes(png, info);
    if (row_bytes != static_cast<size_t>(width) * 4 * (depth / 8))
        png_error(png, "unexpected row layout after expansion");
    src.pixels.resize(row_bytes * height);
    src.rows.resize(height);
    for (int y = 0; y < height; ++y) src.rows[y] = src.pixels.data() + row_bytes * y;
    png_read_image(png, src.rows.data());
    png_destroy_read_struct(&png, &info, nullptr);
    return {};
}

Image read_png(const std::string& path, ImageEncoding encoding) {
    // Whole into memory (bounded): its size is then the size checked, not a later one.
    const std::string file = read_file(path, "PNG image", max_png_file_bytes);
    PngSource src;
    src.file = &file;
    int width = 0, height = 0, depth = 8;
    ImageTransfer tagged = ImageTransfer::Linear;
    double file_gamma = 1;
    const std::string error = decode_png(src, width, height, depth, tagged, file_gamma);
    if (!error.empty())
        throw Error("read_image('" + path + "'): " + error +
                    (src.from_libpng ? "; give the path of a readable PNG file" : ""));
    Transfer transfer;
    transfer.kind = encoding == ImageEncoding::Linear ? ImageTransfer::Linear
                    : encoding == ImageEncoding::Srgb ? ImageTransfer::Srgb
                                                      : tagged;
    // gAMA 1 is linear; the decoding exponent is 1 / gamma (the file stores linear^gamma).
    if (transfer.kind == ImageTransfer::Gamma) {
        transfer.exponent = 1.0 / file_gamma;
        if (std::abs(transfer.exponent - 1.0) < 1e-5) transfer.kind = ImageTransfer::Linear, transfer.exponent = 1.0;
    }
    Image img;
    img.width = width;
    img.height = height;
    img.transfer = transfer.kind;
    img.exponent = transfer.exponent;
    img.rgba.resize(static_cast<size_t>(width) * height * 4);
    const int max = depth == 16 ? 65535 : 255;
    // Every sample value's float once (2^8 or 2^16 of them): v / max, or its decoding in double.
    std::vector<float> colour(max + 1), alpha(max + 1);
    for (int v = 0; v <= max; ++v) {
        alpha[v] = static_cast<float>(v) / static_cast<float>(max);
        colour[v] = transfer.kind == ImageTransfer::Linear ? alpha[v] : static_cast<float>(transfer(double(v) / max));
    }
    const uint8_t* p = src.pixels.data();
    for (size_t i = 0; i < img.rgba.size(); ++i) {
        const int v = depth == 16 ? p[2 * i] << 8 | p[2 * i + 1] : p[i];
        img.rgba[i] = (i % 4 == 3 ? alpha : colour)[v];
    }
    return img;
}

}  // namespace

Image read_image(const std::string& path, ImageEncoding encoding) {
    if (ends_with(path, ".png")) return read_png(path, encoding);
    if (ends_with(path, ".exr")) {
        if (encoding == ImageEncoding::Srgb)
            throw Error("read_image('" + path +
                        "', ImageEncoding::Srgb): EXR files hold linear values, not sRGB; "
                        "read it with ImageEncoding::FromFile or Linear");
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

void write_png_preview(const std::string& path, const Framebuffer& fb, float exposure, Tonemap tonemap) {
    const int w = fb.width(), h = fb.height();
    std::vector<uint8_t> bytes(static_cast<size_t>(w) * h * 4);
    auto encode = [&](float c) {
        float x = std::isfinite(c) ? std::max(c * exposure, 0.0f) : 0.0f;
        switch (tonemap) {
        case Tonemap::None: x = std::min(x, 1.0f); break;
        case Tonemap::Reinhard: x = x / (1.0f + x); break;
        case Tonemap::Aces: x = std::min(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), 1.0f); break;
        }
        if (std::isnan(x)) x = 1.0f;  // c * exposure overflowed to +inf: every curve's limit is 1
        const float s = x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
        return static_cast<uint8_t>(std::lround(std::clamp(s, 0.0f, 1.0f) * 255.0f));
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float* c = fb.color(x, h - 1 - y);  // top row first
            uint8_t* o = &bytes[4 * (static_cast<size_t>(y) * w + x)];
            for (int k = 0; k < 3; ++k) o[k] = encode(c[k]);
            o[3] =
                static_cast<uint8_t>(std::lround(std::clamp(std::isfinite(c[3]) ? c[3] : 0.0f, 0.0f, 1.0f) * 255.0f));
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

void check_texture_storage(const std::string& path, const Image& img, const smash::detail::TextureBase& texture) {
    if (img.transfer == ImageTransfer::Linear) return;
    if (smash::detail::texture_sampler(texture.id()).format != TexelFormat::Unorm8) return;
    throw Error("load_texture('" + path + "'): texture '" + smash::detail::texture_name(texture.id()) +
                "' stores 8-bit linear texels (TexelFormat::Unorm8), which would round the file's colours, decoded "
                "to linear light, to 8 bits (sRGB 1/255 is linear 0.0003 and would become 0); give the texture "
                "TexelFormat::Float32, or load the file with ImageEncoding::Linear if it holds data, not colour");
}

}  // namespace smash::pipeline
