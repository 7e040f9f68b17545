#include "smash/pipeline/framebuffer.hpp"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <cstdint>
#include <string>

#include <unistd.h>

#include "smash/error.hpp"

namespace smash::pipeline {

namespace {

// Width x height, checked (with the tile size and the samples) before anything is allocated for it.
size_t checked_pixels(int width, int height, int tile_size, int samples) {
    if (samples != 1 && samples != 4 && samples != 8)
        throw Error("framebuffer with " + std::to_string(samples) + " samples per pixel: use 1, 4 or 8");
    if (width < 1 || height < 1 || width > 65535 || height > 65535)
        throw Error("framebuffer " + std::to_string(width) + "x" + std::to_string(height) +
                    ": width and height must be 1 .. 65535 (positions travel as 16-bit Param2us)");
    if (tile_size < 4 || tile_size % 4 || tile_size > 1024)
        throw Error("tile size " + std::to_string(tile_size) + ": use a multiple of 4 from 4 to 1024");
    const size_t pixels = size_t(width) * size_t(height);
    // Multisampled: 20 bytes a sample (RGBA float and depth) besides the pixels, refused where
    // they exceed the machine's memory (at most 65535^2 x 8 x 20 bytes: no overflow).
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    const size_t bytes = pixels * size_t(samples) * 20,
                 memory = pages > 0 && page > 0 ? size_t(pages) * size_t(page) : 0;
    if (samples > 1 && memory && bytes > memory)
        throw Error("framebuffer " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                    std::to_string(samples) + " samples per pixel needs " + std::to_string(bytes >> 20) +
                    " MiB of samples, more than this machine's " + std::to_string(memory >> 20) +
                    " MiB: use fewer samples or a smaller framebuffer");
    return pixels;
}

}  // namespace

Framebuffer::Framebuffer(int width, int height, int tile_size, int samples)
    : width_(width), height_(height), tile_(tile_size), samples_(samples),
      color_(checked_pixels(width, height, tile_size, samples) * 4), depth_(color_.size() / 4),
      scolor_(samples > 1 ? color_.size() * size_t(samples) : 0),
      sdepth_(samples > 1 ? depth_.size() * size_t(samples) : 0) {
    tiles_x_ = (width + tile_ - 1) / tile_;
    tiles_y_ = (height + tile_ - 1) / tile_;
    // Fresh memory reads as zeros, the initial clear colour, so the colour is never written where
    // nothing draws (32 MB of a 1920x1080 frame); depth starts at 1.
    std::fill(depth_.data(), depth_.data() + depth_.size(), 1.0f);
    std::fill(sdepth_.data(), sdepth_.data() + sdepth_.size(), 1.0f);
    pending_.assign(tiles(), 0);
    clean_.assign(tiles(), 3);  // zeros and depth 1 are the initial clear values
}

size_t Framebuffer::clear(bool color, bool depth, const float rgba[4], float z) {
    const uint8_t bits = uint8_t((color ? 1 : 0) | (depth ? 2 : 0));
    // A pending clear of a buffer always fills with that buffer's latest clear value: a later
    // clear of the same buffer supersedes an earlier one.
    uint8_t stale = 0;
    if (color && !std::equal(rgba, rgba + 4, clear_rgba_)) stale |= 1;
    if (depth && z != clear_z_) stale |= 2;
    if (color) std::copy(rgba, rgba + 4, clear_rgba_);
    if (depth) clear_z_ = z;
    size_t skipped = 0;
    for (int t = 0; t < tiles(); ++t) {
        clean_[t] &= uint8_t(~stale);
        const uint8_t need = bits & uint8_t(~clean_[t]);
        skipped += need != bits;
        pending_[t] |= need;
    }
    return skipped;
}

Framebuffer::Rect Framebuffer::tile_rect(int tile) const {
    const int x0 = (tile % tiles_x_) * tile_, y0 = (tile / tiles_x_) * tile_;
    return {x0, y0, std::min(x0 + tile_, width_) - x0, std::min(y0 + tile_, height_) - y0};
}

void Framebuffer::fill_clear(const Rect& r, uint8_t bits, float* rgba, size_t rgba_stride, float* z,
                             size_t z_stride) const {
    for (int y = 0; y < r.h; ++y) {
        if (bits & 1) {
            float* c = rgba + size_t(y) * rgba_stride;
            for (int i = 0; i < 4 * r.w; i += 4)
                c[i] = clear_rgba_[0], c[i + 1] = clear_rgba_[1], c[i + 2] = clear_rgba_[2], c[i + 3] = clear_rgba_[3];
        }
        if (bits & 2) std::fill(z + size_t(y) * z_stride, z + size_t(y) * z_stride + r.w, clear_z_);
    }
}

void Framebuffer::fill_clear_samples(const Rect& r, uint8_t bits) {
    if (samples_ == 1) return;
    const int n = r.w * samples_;  // a pixel row's samples, side by side
    for (int y = 0; y < r.h; ++y) {
        if (bits & 1) {
            float* c = sample_color(r.x0, r.y0 + y, 0);
            const float* v = clear_rgba_;
            const uint32_t b0 = std::bit_cast<uint32_t>(v[0]);
            if (b0 == std::bit_cast<uint32_t>(v[1]) && b0 == std::bit_cast<uint32_t>(v[2]) &&
                b0 == std::bit_cast<uint32_t>(v[3]))
                std::fill(c, c + 4 * n, v[0]);  // one value (often 0): a plain fill
            else
                for (int i = 0; i < 4 * n; i += 4) c[i] = v[0], c[i + 1] = v[1], c[i + 2] = v[2], c[i + 3] = v[3];
        }
        for (int k = 0; k < samples_ && (bits & 2); ++k)
            std::fill(sample_depth(r.x0, r.y0 + y, k), sample_depth(r.x0, r.y0 + y, k) + r.w, clear_z_);
    }
}

namespace {

// n pixels' colour, the mean of their S samples (c: a pixel's samples side by side; pairwise sums:
// equal samples resolve to their value exactly), and of n depths the least; S fixed, so that the
// loops vectorise.
template <int S>
void resolve_row(const float* c, const float* const* z, float* out, float* zo, int n) {
    constexpr float inv = 1.0f / float(S);  // exact: S is a power of 2
    for (int p = 0; p < n; ++p) {
        const float* s = c + 4 * S * p;
        for (int ch = 0; ch < 4; ++ch) {
            const auto at = [&](int k) { return s[4 * k + ch]; };
            if constexpr (S == 4) {
                out[4 * p + ch] = ((at(0) + at(1)) + (at(2) + at(3))) * inv;
            } else {
                out[4 * p + ch] = (((at(0) + at(1)) + (at(2) + at(3))) + ((at(4) + at(5)) + (at(6) + at(7)))) * inv;
            }
        }
    }
    for (int i = 0; i < n; ++i) {
        float m = z[0][i];
        for (int k = 1; k < S; ++k) m = std::min(m, z[k][i]);
        zo[i] = m;
    }
}

}  // namespace

namespace {

// resolve_row for S = 4 or 8.
void resolve_rows(int S, const float* c, const float* const* z, float* out, float* zo, int n) {
    if (S == 4) resolve_row<4>(c, z, out, zo, n);
    else resolve_row<8>(c, z, out, zo, n);
}

}  // namespace

void Framebuffer::resolve_samples(int x0, int y0, int x1, int y1) {
    const int S = samples_, n = x1 - x0 + 1;
    for (int y = y0; y <= y1; ++y) {
        const float* z[8];
        for (int k = 0; k < S; ++k) z[k] = sample_depth(x0, y, k);
        resolve_rows(S, sample_color(x0, y, 0), z, color(x0, y), depth(x0, y), n);
    }
}

void Framebuffer::resolve_tile(int tile) {
    const uint8_t bits = pending_[tile];
    if (!bits) return;
    const Rect r = tile_rect(tile);
    fill_clear(r, bits, color(r.x0, r.y0), 4 * size_t(width_), depth(r.x0, r.y0), size_t(width_));
    fill_clear_samples(r, bits);
    clean_[tile] |= bits;
    pending_[tile] = 0;
}

void Framebuffer::clear_rect(int x0, int y0, int x1, int y1, uint8_t color_mask, bool depth, const float rgba[4],
                             float z) {
    const int tx0 = x0 / tile_, tx1 = x1 / tile_, ty0 = y0 / tile_, ty1 = y1 / tile_;
    for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx) {
            const int t = ty * tiles_x_ + tx;
            resolve_tile(t);
            if (color_mask) clean_[t] &= uint8_t(~1);
            if (depth) clean_[t] &= uint8_t(~2);
        }
    for (int y = y0; y <= y1; ++y) {
        if (color_mask)
            for (float* c = color(x0, y); c != color(x1 + 1, y); c += 4)
                for (int ch = 0; ch < 4; ++ch)
                    if (color_mask >> ch & 1) c[ch] = rgba[ch];
        if (depth) std::fill(this->depth(x0, y), this->depth(x1 + 1, y), z);
        if (samples_ > 1 && color_mask)  // every sample of the row's pixels, side by side
            for (float* c = sample_color(x0, y, 0); c != sample_color(x1 + 1, y, 0); c += 4)
                for (int ch = 0; ch < 4; ++ch)
                    if (color_mask >> ch & 1) c[ch] = rgba[ch];
        for (int k = 0; k < samples_ && samples_ > 1 && depth; ++k)
            std::fill(sample_depth(x0, y, k), sample_depth(x1 + 1, y, k), z);
    }
}

void Framebuffer::take_cleared_tile(int tile, float* rgba, float* z, int stride) {
    fill_clear(tile_rect(tile), 3, rgba, 4 * size_t(stride), z, size_t(stride));
    pending_[tile] = 0;
    clean_[tile] = 0;
}

namespace {

// n floats from src to dst, streamed past the cache where dst allows (16-byte aligned stores).
void stream(float* dst, const float* src, size_t n) {
#if defined(__SSE2__)
    size_t i = 0;
    for (; i < n && reinterpret_cast<uintptr_t>(dst + i) % 16; ++i) dst[i] = src[i];
    for (; i + 4 <= n; i += 4) _mm_stream_ps(dst + i, _mm_loadu_ps(src + i));
    for (; i < n; ++i) dst[i] = src[i];
#else
    std::copy(src, src + n, dst);
#endif
}

}  // namespace

void Framebuffer::store_tile(int tile, const float* rgba, const float* z, int stride) {
    const Rect r = tile_rect(tile);
    for (int y = 0; y < r.h; ++y) {
        stream(color(r.x0, r.y0 + y), rgba + 4 * size_t(y) * size_t(stride), 4 * size_t(r.w));
        stream(depth(r.x0, r.y0 + y), z + size_t(y) * size_t(stride), size_t(r.w));
    }
#if defined(__SSE2__)
    _mm_sfence();  // streaming stores are weakly ordered: done before the tile is handed back
#endif
}

void Framebuffer::take_cleared_samples(int tile, float* rgba, float* z, int stride) {
    const Rect r = tile_rect(tile);
    // Colour: a row of S x `stride` samples per pixel row; depth: S rows of `stride` pixels.
    fill_clear({r.x0, r.y0, r.w * samples_, r.h}, 1, rgba, 4 * size_t(samples_) * size_t(stride), nullptr, 0);
    fill_clear({r.x0, r.y0, r.w, r.h * samples_}, 2, nullptr, 0, z, size_t(stride));
    pending_[tile] = 0;
    clean_[tile] = 0;
}

void Framebuffer::store_samples(int tile, const float* rgba, const float* z, int stride) {
    const Rect r = tile_rect(tile);
    const int S = samples_;
    for (int y = 0; y < r.h; ++y) {
        const float* c = rgba + 4 * size_t(S) * size_t(y) * size_t(stride);
        stream(sample_color(r.x0, r.y0 + y, 0), c, 4 * size_t(S) * size_t(r.w));
        const float* d[8];
        for (int k = 0; k < S; ++k) {
            d[k] = z + (size_t(y) * size_t(S) + size_t(k)) * size_t(stride);
            stream(sample_depth(r.x0, r.y0 + y, k), d[k], size_t(r.w));
        }
        resolve_rows(S, c, d, color(r.x0, r.y0 + y), depth(r.x0, r.y0 + y), r.w);
    }
#if defined(__SSE2__)
    _mm_sfence();
#endif
}

}  // namespace smash::pipeline
