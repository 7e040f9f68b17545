// The OpenEXR plugin (libsmash_exr.so): EXR encoding and decoding for write_exr and read_exr,
// the only file that includes OpenEXR. smash_pipeline loads it on the first EXR call (exr.cpp).
#include "exr_plugin.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <string_view>

#include <Imath/ImathMatrix.h>
#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>

#include "smash/atomic_file.hpp"
#include "smash/error.hpp"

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

// Imath multiplies row vectors (p * M), glm column vectors (M * p): the same 16 floats in the
// same order, element [i][j] of one is element [i][j] of the other (each the other's transpose).
template <class T>
Imath::Matrix44<T> to_imath(const std::array<float, 16>& m) {
    Imath::Matrix44<T> r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r[i][j] = T(m[size_t(4 * i + j)]);
    return r;
}

std::array<float, 16> from_imath(const Imath::M44f& m) {
    std::array<float, 16> r{};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r[size_t(4 * i + j)] = m[i][j];
    return r;
}

// Window depth -> distance along the view axis: the pixel centre's window position back through
// the viewport, the depth range and the inverse projection (in double); -z / w of the eye-space
// point. Imath's matrices are the transposes of the column-vector ones: p_eye = p_ndc * inverse.
class EyeDepth {
public:
    EyeDepth(const ExrCamera& c, int width, int height, const std::string& path)
        : w_(width), h_(height), near_(c.depth_near), far_(c.depth_far) {
        bool singular = false;
        try {
            inv_ = to_imath<double>(c.projection).gjInverse(true);  // throws where a pivot is 0
        } catch (const std::invalid_argument&) {
            singular = true;
        }
        if (singular || !(c.depth_far != c.depth_near))
            throw Error(
                "cannot write EXR '" + path + "': the camera's " +
                (singular ? std::string("projection matrix is singular") : std::string("depth range is empty")) +
                ", so window depth cannot be turned into distance; give the matrices the frame was drawn with");
    }
    float operator()(int x, int y, float window) const {
        if (window == far_) return std::numeric_limits<float>::infinity();  // nothing drawn
        const double xn = 2 * (x + 0.5) / w_ - 1, yn = 2 * (y + 0.5) / h_ - 1;
        const double zn = (2 * double(window) - (double(far_) + near_)) / (double(far_) - near_);
        const double v[4] = {xn, yn, zn, 1};
        double z = 0, w = 0;
        for (int k = 0; k < 4; ++k) z += inv_[k][2] * v[k], w += inv_[k][3] * v[k];
        return float(-z / w);
    }

private:
    Imath::M44d inv_;
    int w_, h_;
    float near_, far_;
};

std::string format_cap_date(int64_t unix_seconds) {
    const std::time_t t = std::time_t(unix_seconds);
    std::tm tm{};
    char buf[32] = "";
    if (gmtime_r(&t, &tm)) std::strftime(buf, sizeof buf, "%Y:%m:%d %H:%M:%S", &tm);
    return buf;
}

std::string encode(const ExrFrame& fb, const ExrOptions& options, const std::string& path) {
    const int w = fb.width, h = fb.height;
    const Imf::PixelType type = options.half ? Imf::HALF : Imf::FLOAT;
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    static const char* names[4] = {"R", "G", "B", "A"};
    for (const char* n : names) header.channels().insert(n, Imf::Channel(type));
    const char* depth_name = options.camera ? "Z" : "windowDepth";
    if (options.depth) header.channels().insert(depth_name, Imf::Channel(Imf::FLOAT));
    if (!options.description.empty()) Imf::addComments(header, options.description);
    if (!options.owner.empty()) Imf::addOwner(header, options.owner);
    if (options.capture_time) {
        Imf::addCapDate(header, format_cap_date(*options.capture_time));
        Imf::addUtcOffset(header, 0.0f);
    }
    if (options.frames_per_second)
        Imf::addFramesPerSecond(header,
                                Imf::Rational(options.frames_per_second->first, options.frames_per_second->second));
    std::optional<EyeDepth> eye_depth;
    if (options.camera) {
        const ExrCamera& c = *options.camera;
        Imf::addWorldToCamera(header, to_imath<float>(c.world_to_camera));
        // projection * view for column vectors is view * projection for Imath's row vectors.
        const Imath::M44d to_ndc = to_imath<double>(c.world_to_camera) * to_imath<double>(c.projection);
        Imf::addWorldToNDC(header, Imath::M44f(to_ndc));
        if (options.depth) eye_depth.emplace(c, w, h, path);
    }
    for (const auto& [name, value] : options.attributes) header.insert(name, Imf::StringAttribute(value));

    // EXR scan lines run top to bottom; the framebuffer's row 0 is the bottom one.
    const size_t n = size_t(w) * h;
    std::vector<half> hbuf(options.half ? 4 * n : 0);
    std::vector<float> fbuf(options.half ? 0 : 4 * n), zbuf(options.depth ? n : 0);
    for (int y = 0; y < h; ++y) {
        const float* src = fb.rgba + 4 * size_t(h - 1 - y) * w;
        for (size_t i = 0; i < 4 * size_t(w); ++i) {
            if (options.half) hbuf[4 * size_t(y) * w + i] = half(src[i]);
            else fbuf[4 * size_t(y) * w + i] = src[i];
        }
        if (!options.depth) continue;
        const float* z = fb.depth + size_t(h - 1 - y) * w;
        float* to = &zbuf[size_t(y) * w];
        if (eye_depth)
            for (int x = 0; x < w; ++x) to[x] = (*eye_depth)(x, h - 1 - y, z[x]);
        else std::copy(z, z + w, to);
    }
    Imf::FrameBuffer frame;
    const size_t elem = options.half ? sizeof(half) : sizeof(float);
    char* base = options.half ? reinterpret_cast<char*>(hbuf.data()) : reinterpret_cast<char*>(fbuf.data());
    for (int c = 0; c < 4; ++c) frame.insert(names[c], Imf::Slice(type, base + c * elem, 4 * elem, 4 * elem * w));
    if (options.depth)
        frame.insert(depth_name,
                     Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(zbuf.data()), sizeof(float), sizeof(float) * w));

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
// header already holds (OpenEXR's own: channels, compression, the windows, ...), or one of the
// standard attributes ExrOptions sets by its fields.
void check_attribute_names(const std::string& path, const ExrOptions& options) {
    const Imf::Header standard(1, 1);
    static const char* fields[] = {"comments",        "owner",         "capDate",    "utcOffset",
                                   "framesPerSecond", "worldToCamera", "worldToNDC", "smash"};
    for (const auto& entry : options.attributes) {
        const std::string& name = entry.first;
        std::string why;
        if (name.empty()) why = "an extra header attribute has an empty name";
        else if (name.size() > 31) why = "the header attribute name '" + name + "' is longer than 31 characters";
        else if (name == "channels" || standard.find(name) != standard.end() ||
                 std::find_if(std::begin(fields), std::end(fields), [&](const char* f) { return name == f; }) !=
                     std::end(fields))
            why = "the header attribute name '" + name + "' is one OpenEXR or smash sets itself";
        if (!why.empty()) throw Error("cannot write EXR '" + path + "': " + why + "; pick another name");
    }
}

void write_exr_file(const std::string& path, const ExrFrame& fb, const ExrOptions& options) {
    check_attribute_names(path, options);
    std::string bytes;
    try {
        bytes = encode(fb, options, path);
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error("cannot write EXR '" + path + "': encoding failed (" + e.what() +
                    "); free memory or render smaller");
    }
    write_file_atomically(path, bytes, "EXR");
}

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
// size of the image is allocated: at most max_pixels (max_image_pixels), and no more than the file's bytes
// can encode (a scan-line file stores an offset, a line number and a size per chunk, and its
// pixels compressed at most packing().ratio times).
void check_size(const std::string& path, const Imf::Header& header, int64_t w, int64_t h, size_t max_pixels) {
    if (w < 1 || h < 1)
        refuse(path, "its data window is empty (" + std::to_string(w) + " x " + std::to_string(h) + ")");
    if (w * h > int64_t(max_pixels))
        refuse(path, "it declares " + std::to_string(w) + " x " + std::to_string(h) +
                         " pixels, more than the limit of " + std::to_string(max_pixels) + "; scale it down");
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

ExrImage read_exr_file(const std::string& path, size_t max_pixels) {
    ExrImage img;
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        const Imath::Box2i dw = header.dataWindow();
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
        check_size(path, header, w, h, max_pixels);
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
        const bool has_window = channels.findChannel("windowDepth") != nullptr;
        if (Imf::hasComments(header)) img.description = Imf::commentsAttribute(header).value();
        else if (const auto* a = header.findTypedAttribute<Imf::StringAttribute>("smash")) img.description = a->value();
        if (Imf::hasOwner(header)) img.owner = Imf::ownerAttribute(header).value();
        if (Imf::hasCapDate(header)) img.capture_date = Imf::capDateAttribute(header).value();
        if (Imf::hasFramesPerSecond(header)) {
            const Imf::Rational r = Imf::framesPerSecondAttribute(header).value();
            img.frames_per_second = std::pair<int, unsigned>(r.n, r.d);
        }
        if (Imf::hasWorldToCamera(header))
            img.world_to_camera = from_imath(Imf::worldToCameraAttribute(header).value());
        if (Imf::hasWorldToNDC(header)) img.world_to_ndc = from_imath(Imf::worldToNDCAttribute(header).value());
        static const char* standard_strings[] = {"comments", "owner", "capDate", "smash"};
        for (auto a = header.begin(); a != header.end(); ++a) {
            const auto* s = dynamic_cast<const Imf::StringAttribute*>(&a.attribute());
            if (s && std::none_of(std::begin(standard_strings), std::end(standard_strings),
                                  [&](const char* n) { return a.name() == std::string(n); }))
                img.attributes[a.name()] = s->value();
        }
        // Rows straight into place, the file's first (top) row last: slices address pixel (x, y)
        // of the data window, so the base is shifted to make dw.min land on the top row's start.
        img.rgba.resize(4 * n);
        img.depth.resize(has_z ? n : 0);
        img.window_depth.resize(has_window ? n : 0);
        const ptrdiff_t row = 4 * ptrdiff_t(w);
        float* top = img.rgba.data() + (h - 1) * row;
        Imf::FrameBuffer frame;
        static const char* names[4] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c) {
            const char* name = grey && c == 0 ? "Y" : names[c];
            if (grey && (c == 1 || c == 2)) continue;  // copied from Y below
            frame.insert(
                name,
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(top + c - 4 * ptrdiff_t(dw.min.x) + row * dw.min.y),
                           4 * sizeof(float), -row * ptrdiff_t(sizeof(float)), 1, 1, c == 3 ? 1.0 : 0.0));
        }
        auto single = [&](const char* name, std::vector<float>& to) {
            if (to.empty()) return;
            float* ztop = to.data() + (h - 1) * w;
            frame.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(ztop - dw.min.x + w * dw.min.y),
                                          sizeof(float), -w * ptrdiff_t(sizeof(float))));
        };
        single("Z", img.depth);
        single("windowDepth", img.window_depth);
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

class OpenExrCodec final : public ExrCodec {
public:
    void write(const std::string& path, const ExrFrame& frame, const ExrOptions& options) const override {
        write_exr_file(path, frame, options);
    }
    ExrImage read(const std::string& path, size_t max_pixels) const override { return read_exr_file(path, max_pixels); }
};

}  // namespace

}  // namespace smash::pipeline

// The plugin's entry (exr_plugin.hpp): the codec for a caller of this very build only.
extern "C" const smash::pipeline::ExrCodec* smash_exr_plugin_v1(const char* caller_stamp, const char** plugin_stamp) {
    static const smash::pipeline::OpenExrCodec codec;
    *plugin_stamp = SMASH_EXR_PLUGIN_STAMP;
    return caller_stamp && std::string_view(caller_stamp) == SMASH_EXR_PLUGIN_STAMP ? &codec : nullptr;
}
