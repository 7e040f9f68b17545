// write_exr and read_exr: the OpenEXR plugin (libsmash_exr.so, exr_openexr.cpp) loaded on the
// first call, from beside libsmash_ir, and called through.
#include "smash/pipeline/exr.hpp"

#include <atomic>
#include <mutex>

#include "exr_plugin.hpp"
#include "smash/error.hpp"
#include "smash/pipeline/image.hpp"
#include "smash/plugin.hpp"

namespace smash::pipeline {

namespace {

std::atomic<const ExrCodec*> g_codec{nullptr};
std::mutex g_mutex;  // the first load, and the test's path

// A function's static, so that a program's own static constructors may write EXRs already.
std::string& test_path() {
    static std::string path;
    return path;
}

// The codec, loaded once. A failure is not remembered: the next call tries again (and, where the
// plugin is still missing, throws the same Error).
const ExrCodec& codec() {
    if (const ExrCodec* c = g_codec.load(std::memory_order_acquire)) return *c;
    std::lock_guard lock(g_mutex);
    if (const ExrCodec* c = g_codec.load(std::memory_order_relaxed)) return *c;
    const std::string& dir = ir_library_directory();
    const std::string path = test_path().empty() ? plugin_path(dir, SMASH_EXR_PLUGIN_FILE) : test_path();
    auto entry = reinterpret_cast<ExrPluginEntry>(
        load_plugin_entry(path, SMASH_EXR_PLUGIN_ENTRY, "smash's OpenEXR plugin", dir, "libsmash_ir.so"));
    const char* stamp = nullptr;
    const ExrCodec* c = entry(SMASH_EXR_PLUGIN_STAMP, &stamp);
    if (!c)
        throw Error("cannot load smash's OpenEXR plugin '" + path + "': it belongs to another smash build (" +
                    (stamp ? stamp : "no stamp") +
                    ") than this program's smash_pipeline (" SMASH_EXR_PLUGIN_STAMP
                    "); reinstall smash so that the plugin beside libsmash_ir.so and the libsmash_pipeline.a this "
                    "program was linked with come from one build, and relink the program");
    g_codec.store(c, std::memory_order_release);
    return *c;
}

// The codec, or the load's Error saying which file the program was about to read or write.
const ExrCodec& codec_for(const char* action, const std::string& file) {
    try {
        return codec();
    } catch (const Error& e) {
        throw Error(std::string("cannot ") + action + " EXR '" + file + "': " + e.what());
    }
}

}  // namespace

void set_exr_plugin_path_for_test(const std::string& path) {
    std::lock_guard lock(g_mutex);
    test_path() = path;
}

void write_exr(const std::string& path, const Framebuffer& fb, const ExrOptions& options) {
    codec_for("write", path)
        .write(path, ExrFrame{fb.width(), fb.height(), fb.color().data(), fb.depth().data()}, options);
}

ExrImage read_exr(const std::string& path) { return codec_for("read", path).read(path, max_image_pixels); }

}  // namespace smash::pipeline
