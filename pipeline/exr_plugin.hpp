// Internal: the interface between write_exr / read_exr (exr.cpp, in smash_pipeline) and the
// OpenEXR plugin (exr_openexr.cpp, libsmash_exr.so) that they load with dlopen on their first call,
// so that a program that never reads or writes an EXR never maps OpenEXR.
#pragma once

#include <cstddef>
#include <string>

#include "smash/pipeline/exr.hpp"

namespace smash::pipeline {

// The pixels write_exr hands the plugin: `width` x `height`, row 0 at the bottom as in the
// Framebuffer, 4 floats of colour and 1 of depth per pixel, rows without gaps.
struct ExrFrame {
    int width = 0, height = 0;
    const float* rgba = nullptr;
    const float* depth = nullptr;
};

// What the plugin does: write_exr's and read_exr's work, with their contracts (exr.hpp); read
// refuses a data window over `max_pixels` (max_image_pixels, image.hpp). Both thread-safe; both
// throw smash::Error.
class ExrCodec {
public:
    virtual void write(const std::string& path, const ExrFrame& frame, const ExrOptions& options) const = 0;
    virtual ExrImage read(const std::string& path, size_t max_pixels) const = 0;

protected:
    ~ExrCodec() = default;
};

// The plugin's one exported function. It sets *plugin_stamp to its own stamp (the smash build it
// belongs to: SMASH_EXR_PLUGIN_STAMP, the version, the compiler, the interface's hash and a hash
// of the build's configuration) and returns its codec only when `caller_stamp` is the same: a plugin from another
// build, whose ExrOptions or ExrImage may differ from the caller's, is never called (nullptr).
#define SMASH_EXR_PLUGIN_ENTRY "smash_exr_plugin_v1"
using ExrPluginEntry = const ExrCodec* (*)(const char* caller_stamp, const char** plugin_stamp);

// For tests: load the plugin from `path` instead of beside libsmash_ir ("" restores that). Takes
// effect only while the plugin is not loaded yet: a load that failed is tried again on the next
// call, one that succeeded is kept until the process ends.
void set_exr_plugin_path_for_test(const std::string& path);

}  // namespace smash::pipeline
