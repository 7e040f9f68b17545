// The framebuffer: RGBA float colour and float depth, row 0 at the bottom (GL's window origin),
// cut into square tiles that the rasterizer's threads own one at a time; with multisampling (4 or
// 8 samples), per-sample colour and depth beside them, which the rasterizer resolves into the
// pixels at the end of each tile it draws.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "smash/huge_pages.hpp"

namespace smash::pipeline {

class Framebuffer {
public:
    // samples: 1, 4 or 8 (else smash::Error, before anything is allocated).
    Framebuffer(int width, int height, int tile_size, int samples = 1);

    int width() const { return width_; }
    int height() const { return height_; }
    int tile_size() const { return tile_; }
    int tiles_x() const { return tiles_x_; }
    int tiles_y() const { return tiles_y_; }
    int tiles() const { return tiles_x_ * tiles_y_; }
    int samples() const { return samples_; }

    // Pixel (x, y): 4 floats of colour, 1 of depth. Row-major from the bottom row.
    float* color(int x, int y) { return color_.data() + 4 * (size_t(y) * width_ + x); }
    const float* color(int x, int y) const { return color_.data() + 4 * (size_t(y) * width_ + x); }
    float* depth(int x, int y) { return depth_.data() + size_t(y) * width_ + x; }
    const float* depth(int x, int y) const { return depth_.data() + size_t(y) * width_ + x; }
    std::span<const float> color() const { return {color_.data(), color_.size()}; }
    std::span<const float> depth() const { return {depth_.data(), depth_.size()}; }
    // Multisampled (samples() > 1): sample k of pixel (x, y), 4 floats of colour and 1 of depth.
    // Depth: each pixel row is samples() rows of width() pixels, one per sample, so that a
    // sample's depths over a block of pixels are rows as in depth() (the rasterizer's vector
    // loads and stores). Colour: a pixel's samples side by side, 4 x samples() floats, so that
    // the compositor writes a fragment's samples into one or two cache lines. color() and depth()
    // hold the resolve: the box filter (the mean) of the samples' colours, and the least of their
    // depths (the nearest with the default Less).
    float* sample_color(int x, int y, int k) {
        return scolor_.data() + 4 * ((size_t(y) * width_ + x) * samples_ + size_t(k));
    }
    float* sample_depth(int x, int y, int k) {
        return sdepth_.data() + (size_t(y) * samples_ + size_t(k)) * width_ + x;
    }
    // Resolves the samples of pixels [x0, x1] x [y0, y1] into color() and depth().
    void resolve_samples(int x0, int y0, int x1, int y1);

    // Clears are deferred: clear() marks the tiles, and a tile is filled when the rasterizer
    // first visits it or when resolve_tile() runs (read-back). A tile that still holds the clear
    // values (nothing drew into it since it was last cleared) is not marked: clear() returns how
    // many tile clears it skipped that way.
    size_t clear(bool color, bool depth, const float rgba[4], float z);
    bool tile_pending(int tile) const { return pending_[tile] != 0; }
    // A clear of the pixels [x0, x1] x [y0, y1] (inside the framebuffer) at once: the colour
    // channels of color_mask (bit k: channel k) and the depth if `depth`, over the tiles it
    // meets (their pending clears first). The scissor test and the colour mask make it.
    void clear_rect(int x0, int y0, int x1, int y1, uint8_t color_mask, bool depth, const float rgba[4], float z);
    void resolve_tile(int tile);
    // The rasterizer is about to write into `tile` (after resolving it).
    void touch_tile(int tile) { clean_[tile] = 0; }
    // A tile whose colour and depth both wait for a clear can be rasterized in a buffer of its
    // own: take_cleared_tile() fills `rgba` and `z` (rows of `stride` pixels) with the clear
    // values and hands the tile over (no longer pending; the framebuffer's copy is stale until
    // store_tile() writes the buffers back, by non-temporal stores).
    bool tile_cleared(int tile) const { return pending_[tile] == 3; }
    void take_cleared_tile(int tile, float* rgba, float* z, int stride);
    void store_tile(int tile, const float* rgba, const float* z, int stride);
    // Multisampled, the same for the samples: take_cleared_samples() fills a tile's samples laid
    // out as sample_color() and sample_depth() with rows of `stride` pixels (depth: pixel row y,
    // sample k is row y * samples() + k; colour: row y holds 4 x samples() floats a pixel) with
    // the clear values and hands the tile over; store_samples()
    // writes them back (non-temporal stores) and resolves them into color() and depth() (the
    // same mean and least as resolve_samples()).
    void take_cleared_samples(int tile, float* rgba, float* z, int stride);
    void store_samples(int tile, const float* rgba, const float* z, int stride);

private:
    struct Rect {
        int x0, y0, w, h;  // a tile's first pixel and size (cut at the framebuffer's edge)
    };
    Rect tile_rect(int tile) const;
    // The clear values into a tile's rows (bit 0: colour, bit 1: depth; strides in floats).
    void fill_clear(const Rect& r, uint8_t bits, float* rgba, size_t rgba_stride, float* z, size_t z_stride) const;
    void fill_clear_samples(const Rect& r, uint8_t bits);  // the same into the samples (multisampled)

    int width_, height_, tile_, tiles_x_, tiles_y_, samples_;
    FreshFloats color_, depth_;
    FreshFloats scolor_, sdepth_;   // multisampled only: 4 x samples and samples floats per pixel
    std::vector<uint8_t> pending_;  // bit 0: colour, bit 1: depth
    std::vector<uint8_t> clean_;    // the same bits: the tile holds the current clear values
    float clear_rgba_[4] = {0, 0, 0, 0};
    float clear_z_ = 1;
};

}  // namespace smash::pipeline
