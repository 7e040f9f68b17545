// What bench/limits' loops read: the PEER_SCENE fragments as spans of adjacent pixels with their
// inputs (from the covered pixels of a frame smash drew, shaded analytically on the exact
// sphere), the scene's textures as RGBA8 words, and 64-byte-aligned float buffers.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "image.hpp"
#include "kernels.hpp"
#include "peer_scene.hpp"

namespace smash::limits {

// n floats, 64-byte aligned, uninitialised.
struct AlignedFloats {
    std::unique_ptr<float[], decltype(&std::free)> data{nullptr, &std::free};
    size_t size = 0;
    explicit AlignedFloats(size_t n = 0);
    float* get() const { return data.get(); }
};

// The fragments one loop shades, for `lanes` lanes a step.
struct Spans {
    int lanes = 0;
    std::vector<int32_t> pixel;  // first pixel of each span, y * width + x with x a multiple of lanes
    std::vector<uint32_t> mask;  // its lanes
    AlignedFloats inputs;        // input_count * lanes floats a span
    int64_t fragments = 0;       // set lanes over all spans
    int64_t covered = 0;         // distinct pixels among them
    size_t count() const { return pixel.size(); }
};

// The spans of the pixels `frame` covers (alpha == 1), each once, then the first of them again
// until the spans hold at least `fragments` lanes (a frame that shades some pixels twice): row by
// row, lanes-aligned. The inputs are the vertex shader's outputs at each pixel's point of the exact
// sphere (the tessellation's vertices lie on it), and phong's rho2 (the squared texel footprint,
// from the uv of the neighbouring pixels) or marble's xm.
Spans make_spans(const peer::PeerScene& scene, const peer::Image& frame, peer::Shading which, int lanes,
                 int64_t fragments);

// The scene's kd and ks MIP chains as RGBA8 words (R in the low byte), all levels in one array,
// level k at offset[k].
struct Textures {
    std::vector<uint32_t> kd, ks, kd_tab, ks_tab;
    std::vector<int32_t> level_offset;
    std::vector<int32_t> perm512;  // Perlin's table twice
    alignas(64) uint8_t perm_bytes[256];
};
Textures make_textures(const peer::PeerScene& scene);

}  // namespace smash::limits
