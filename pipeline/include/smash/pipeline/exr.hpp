// OpenEXR output (and input, for tests and tools) of a framebuffer. OpenEXR itself is in a plugin
// (libsmash_exr.so, beside libsmash_ir.so) that the first write_exr or read_exr loads: a plugin
// that is missing, is not that plugin or comes from another smash build is a smash::Error naming
// the path tried, the cause and the fix (reinstall smash).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "smash/pipeline/framebuffer.hpp"

namespace smash::pipeline {

// What a frame was seen through, for the depth channel and the camera attributes. Matrices are
// column-major as in GL and glm (element [4 * column + row]), acting on column vectors.
struct ExrCamera {
    std::array<float, 16> world_to_camera{};  // the view matrix: world -> eye, the camera looking down -z
    std::array<float, 16> projection{};       // eye -> clip
    float depth_near = 0, depth_far = 1;      // the depth range the frame was drawn with (glDepthRange)
};

struct ExrOptions {
    bool half = true;  // RGBA as half floats; false: 32-bit floats
    // Write the depth as a 32-bit float channel. With `camera`: `Z`, the distance from the camera
    // along its view axis (eye-space depth, positive in front of it, what compositing tools read
    // as Z), +inf where nothing was drawn (the far end of the depth range, what a clear to 1
    // leaves). Without a camera the projection is unknown: the window depth in [0, 1] goes to a
    // channel named `windowDepth`, never `Z`.
    bool depth = false;
    std::optional<ExrCamera> camera;  // also the worldToCamera and worldToNDC attributes
    // Standard OpenEXR attributes (ImfStandardAttributes.h), each written when given:
    std::string description;              // `comments`: scene and render settings
    std::string owner;                    // `owner`
    std::optional<int64_t> capture_time;  // `capDate` (UTC, "YYYY:MM:DD hh:mm:ss") and `utcOffset` 0, from Unix seconds
    std::optional<std::pair<int, unsigned>> frames_per_second;  // `framesPerSecond`, numerator / denominator
    // More string attributes for the header, by name (smash-render's "smashVersion" and
    // "smashRender", which --resume compares). A name OpenEXR reserves for its own attributes
    // (channels, compression, dataWindow, ...), one of the standard ones above, or an empty name
    // throws smash::Error.
    std::map<std::string, std::string> attributes;
};

// Writes RGBA (and the depth) with the framebuffer's bottom row as the image's last scan line. Encoded
// in memory, then written with write_file_atomically: `path` holds its previous file or the whole
// new one, never a truncated one (a full disk, a kill). Throws smash::Error naming the path and
// the cause.
void write_exr(const std::string& path, const Framebuffer& fb, const ExrOptions& options = {});

struct ExrImage {
    int width = 0, height = 0;
    std::vector<float> rgba;          // row 0 at the bottom, as in the Framebuffer
    std::vector<float> depth;         // the Z channel; empty without one
    std::vector<float> window_depth;  // the windowDepth channel; empty without one
    bool half = false;                // the R channel's pixel type
    std::string description;          // the `comments` attribute (or an older smash's "smash"), empty if absent
    std::string owner;                // `owner`, empty if absent
    std::string capture_date;         // `capDate` as written, empty if absent
    std::optional<std::pair<int, unsigned>> frames_per_second;
    std::optional<std::array<float, 16>> world_to_camera, world_to_ndc;  // column-major, as ExrCamera
    std::map<std::string, std::string> attributes;                       // every other string attribute of the header
};
// Reads an EXR file written by write_exr, or any EXR with R, G, B (a missing one reads 0, A 1)
// or with Y (read as grey into R, G and B). Throws smash::Error naming the file: for chroma (RY,
// BY), a layer without top-level colour (diffuse.R), no colour at all (only Z, listing the
// channels), and a data window over max_image_pixels (image.hpp) or larger than the file's bytes
// can encode, refused before it is allocated.
ExrImage read_exr(const std::string& path);

}  // namespace smash::pipeline
