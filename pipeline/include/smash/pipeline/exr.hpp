// OpenEXR output (and input, for tests and tools) of a framebuffer. Only exr.cpp includes OpenEXR.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "smash/pipeline/framebuffer.hpp"

namespace smash::pipeline {

struct ExrOptions {
    bool half = true;          // RGBA as half floats; false: 32-bit floats
    bool depth = false;        // add a 32-bit float Z channel
    std::string description;   // the "smash" header attribute: scene and render settings
    // More string attributes for the header, by name (smash-render's "smashVersion" and
    // "smashRender", which --resume compares). A name OpenEXR reserves for its own attributes
    // (channels, compression, dataWindow, ...) or "smash" itself throws smash::Error, as does an
    // empty name.
    std::map<std::string, std::string> attributes;
};

// Writes RGBA (and Z) with the framebuffer's bottom row as the image's last scan line. Encoded
// in memory, then written with write_file_atomically: `path` holds its previous file or the whole
// new one, never a truncated one (a full disk, a kill). Throws smash::Error naming the path and
// the cause.
void write_exr(const std::string& path, const Framebuffer& fb, const ExrOptions& options = {});

struct ExrImage {
    int width = 0, height = 0;
    std::vector<float> rgba;   // row 0 at the bottom, as in the Framebuffer
    std::vector<float> depth;  // empty without a Z channel
    bool half = false;         // the R channel's pixel type
    std::string description;   // the "smash" attribute, empty if absent
    std::map<std::string, std::string> attributes;  // every other string attribute of the header
};
// Reads an EXR file written by write_exr, or any EXR with R, G, B (a missing one reads 0, A 1)
// or with Y (read as grey into R, G and B). Throws smash::Error naming the file: for chroma (RY,
// BY), a layer without top-level colour (diffuse.R), no colour at all (only Z, listing the
// channels), and a data window over max_image_pixels (image.hpp) or larger than the file's bytes
// can encode, refused before it is allocated.
ExrImage read_exr(const std::string& path);

}  // namespace smash::pipeline
