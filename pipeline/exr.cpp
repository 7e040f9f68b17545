// EXR I/O: the only file that includes OpenEXR.
#include "smash/pipeline/exr.hpp"

#include <sys/stat.h>

#include <algorithm>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include "smash/atomic_file.hpp"
#include "smash/error.hpp"
#include "smash/pipeline/image.hpp"

namespace smash::pipeline {

namespace {

// The file in memory. OutputFile's destructor writes the line offsets and swallows any error, so
// the image is encoded here, where a write cannot fail but by running out of memory (remembered),
// and only the finished bytes go to disk, through the one checked path.
class MemoryStream : public Imf::OStream {
public:
    explicit MemoryStream(size_t expected) : Imf::OStream("<memory>") { bytes.reserve(expected); }
    void write(const char c[], int n) override {
        try {
            // Appended (the usual case: OpenEXR seeks back only to fill in the line offsets).
            if (pos_ == bytes.size()) bytes.append(c, size_t(n));
            else bytes.replace(pos_, std::min(size_t(n), bytes.size() - pos_), c, size_t(n));
            pos_ += size_t(n);
        } catch (...) {
            failed = true;
            throw;
        }
    }
    uint64_t tellp() override { return pos_; }
    void seekp(uint64_t pos) override { pos_ = size_t(pos); }

    std::string bytes;
    bool failed = false;

private:
    size_t pos_ = 0;
};

std::string encode(const Framebuffer& fb, const ExrOptions& options) {
    const int w = fb.width(), h = fb.height();
    const Imf::PixelType type = options.half ? Imf::HALF : Imf::FLOAT;
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    static const char* names[4] = {"R", "G", "B", "A"};
    for (const char* n : names) header.channels().insert(n, Imf::Channel(type));
    if (options.depth) header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    header.insert("smash", Imf::StringAttribute(options.description));
    for (const auto& [name, value] : options.attributes) header.insert(name, Imf::StringAttribute(value));

    // EXR scan lines run top to bottom; the framebuffer's row 0 is the bottom one.
    const size_t n = size_t(w) * h;
    std::vector<half> hbuf(options.half ? 4 * n : 0);
    std::vector<float> fbuf(options.half ? 0 : 4 * n), zbuf(options.depth ? n : 0);
    for (int y = 0; y < h; ++y) {
        const float* src = fb.color(0, h - 1 - y);
        for (size_t i = 0; i < 4 * size_t(w); ++i) {
            if (options.half) hbuf[4 * size_t(y) * w + i] = half(src[i]);
            else fbuf[4 * size_t(y) * w + i] = src[i];
        }
        if (options.depth) std::copy(fb.depth(0, h - 1 - y), fb.depth(0, h - 1 - y) + w, &zbuf[size_t(y) * w]);
    }
    Imf::FrameBuffer frame;
    const size_t elem = options.half ? sizeof(half) : sizeof(float);
    char* base = options.half ? reinterpret_cast<char*>(hbuf.data()) : reinterpret_cast<char*>(fbuf.data());
    for (int c = 0; c < 4; ++c) frame.insert(names[c], Imf::Slice(type, base + c * elem, 4 * elem, 4 * elem * w));
    if (options.depth)
        frame.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(zbuf.data()), sizeof(float), sizeof(float) * w));

    MemoryStream out(n * (options.half ? 8 : 16) + zbuf.size() * 4 + 4096);  // the size uncompressed
    {
        Imf::OutputFile file(out, header);
        file.setFrameBuffer(frame);
        file.writePixels(h);
    }
    if (out.failed) throw std::bad_alloc();
    return std::move(out.bytes);
}

// The attribute names write_exr refuses in ExrOptions::attributes: empty, longer than OpenEXR's
// 31 characters (the limit of files without long names, which every reader takes), or one the
// header already holds (OpenEXR's own: channels, compression, the windows, ...; and "smash").
void check_attribute_names(const std::string& path, const ExrOptions& options) {
    const Imf::Header standard(1, 1);
    for (const auto& entry : options.attributes) {
        const std::string& name = entry.first;
        std::string why;
        if (name.empty()) why = "an extra header attribute has an empty name";
        else if (name.size() > 31)
            why = "the header attribute name '" + name + "' is longer than 31 characters";
        else if (name == "smash" || name == "channels" || standard.find(name) != standard.end())
            why = "the header attribute name '" + name + "' is one OpenEXR or smash sets itself";
        if (!why.empty()) throw Error("cannot write EXR '" + path + "': " + why + "; pick another name");
    }
}

}  // namespace

void write_exr(const std::string& path, const Framebuffer& fb, const ExrOptions& options) {
    check_attribute_names(path, options);
    std::string bytes;
    try {
        bytes = encode(fb, options);
    } catch (const std::exception& e) {
        throw Error("cannot write EXR '" + path + "': encoding failed (" + e.what() + "); free memory or render smaller");
    }
    write_file_atomically(path, bytes, "EXR");
}

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
    throw Error("cannot read EXR '" + path + "': " + why);
}

// Scan lines per chunk, and how many times at most each compression shrinks the pixel bytes
// (0: no useful bound): zlib (deflate) at most 1032:1, PXR24 first drops a float's low byte, RLE
// codes a run of 128 bytes in 2.
struct Packing {
    int lines;
    double ratio;
};
Packing packing(Imf::Compression c) {
    switch (c) {
        case Imf::NO_COMPRESSION: return {1, 1};
        case Imf::RLE_COMPRESSION: return {1, 64};
        case Imf::ZIPS_COMPRESSION: return {1, 1032};
        case Imf::ZIP_COMPRESSION: return {16, 1032};
        case Imf::PXR24_COMPRESSION: return {16, 1032 * 4.0 / 3};
        case Imf::DWAB_COMPRESSION: return {256, 0};
        default: return {32, 0};  // PIZ, B44, B44A, DWAA
    }
}

// Refuses a data window that the file cannot hold or smash would not read, before anything the
// size of the image is allocated: at most max_image_pixels, and no more than the file's bytes
// can encode (a scan-line file stores an offset, a line number and a size per chunk, and its
// pixels compressed at most packing().ratio times).
void check_size(const std::string& path, const Imf::Header& header, int64_t w, int64_t h) {
    if (w < 1 || h < 1) refuse(path, "its data window is empty (" + std::to_string(w) + " x " + std::to_string(h) + ")");
    if (w * h > int64_t(max_image_pixels))
        refuse(path, "it declares " + std::to_string(w) + " x " + std::to_string(h) + " pixels, more than the limit of " +
                         std::to_string(max_image_pixels) + "; scale it down");
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || header.hasTileDescription()) return;
    const Packing p = packing(header.compression());
    int64_t pixel_bytes = 0;
    for (auto c = header.channels().begin(); c != header.channels().end(); ++c)
        if (c.channel().xSampling == 1 && c.channel().ySampling == 1)
            pixel_bytes += c.channel().type == Imf::HALF ? 2 : 4;
    const double chunks = double((h + p.lines - 1) / p.lines);
    double need = chunks * (8 + 8 + 1);
    if (p.ratio > 0) need = std::max(need, double(pixel_bytes) * double(w) * double(h) / p.ratio);
    if (double(st.st_size) < need)
        refuse(path, "it declares " + std::to_string(w) + " x " + std::to_string(h) + " pixels but holds only " +
                         std::to_string(st.st_size) + " bytes, fewer than those pixels need (" +
                         std::to_string(int64_t(need)) + "); the file is truncated or damaged");
}

std::string channel_list(const Imf::ChannelList& channels) {
    std::string s;
    for (auto c = channels.begin(); c != channels.end(); ++c) s += std::string(s.empty() ? "" : ", ") + c.name();
    return s.empty() ? "none" : s;
}

}  // namespace

ExrImage read_exr(const std::string& path) {
    ExrImage img;
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        const Imath::Box2i dw = header.dataWindow();
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
        check_size(path, header, w, h);
        img.width = int(w);
        img.height = int(h);
        const size_t n = size_t(w) * size_t(h);
        const Imf::ChannelList& channels = header.channels();
        // Colour is R, G, B (a missing one reads 0), or else Y alone, read as grey. Chroma (RY, BY)
        // and channels under a layer name (diffuse.R) have no single obvious meaning: refused.
        const bool rgb = channels.findChannel("R") || channels.findChannel("G") || channels.findChannel("B");
        const bool grey = !rgb && channels.findChannel("Y");
        if (channels.findChannel("RY") || channels.findChannel("BY"))
            refuse(path, "it holds luminance and chroma channels (" + channel_list(channels) +
                             "); smash reads R, G, B (A, Z) or Y (A) images: convert it to RGB");
        if (!rgb && !grey)
            refuse(path, "it has no R, G, B or Y channel (channels: " + channel_list(channels) +
                             "); smash reads R, G, B (A, Z) or Y (A) images: save the layer to read as RGB");
        const Imf::Channel* first = channels.findChannel(grey ? "Y" : "R");
        img.half = first && first->type == Imf::HALF;
        const bool has_z = channels.findChannel("Z") != nullptr;
        if (const auto* a = header.findTypedAttribute<Imf::StringAttribute>("smash")) img.description = a->value();
        for (auto a = header.begin(); a != header.end(); ++a)
            if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&a.attribute()); s && a.name() != std::string("smash"))
                img.attributes[a.name()] = s->value();
        // Rows straight into place, the file's first (top) row last: slices address pixel (x, y)
        // of the data window, so the base is shifted to make dw.min land on the top row's start.
        img.rgba.resize(4 * n);
        img.depth.resize(has_z ? n : 0);
        const ptrdiff_t row = 4 * ptrdiff_t(w);
        float* top = img.rgba.data() + (h - 1) * row;
        Imf::FrameBuffer frame;
        static const char* names[4] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c) {
            const char* name = grey && c == 0 ? "Y" : names[c];
            if (grey && (c == 1 || c == 2)) continue;  // copied from Y below
            frame.insert(name, Imf::Slice(Imf::FLOAT,
                                          reinterpret_cast<char*>(top + c - 4 * ptrdiff_t(dw.min.x) + row * dw.min.y),
                                          4 * sizeof(float), -row * ptrdiff_t(sizeof(float)), 1, 1, c == 3 ? 1.0 : 0.0));
        }
        if (has_z) {
            float* ztop = img.depth.data() + (h - 1) * w;
            frame.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(ztop - dw.min.x + w * dw.min.y),
                                         sizeof(float), -w * ptrdiff_t(sizeof(float))));
        }
        file.setFrameBuffer(frame);
        file.readPixels(dw.min.y, dw.max.y);
        if (grey)
            for (size_t i = 0; i < n; ++i) img.rgba[4 * i + 1] = img.rgba[4 * i + 2] = img.rgba[4 * i];
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error("cannot read EXR '" + path + "': " + e.what());
    }
    return img;
}

}  // namespace smash::pipeline
