// A tile's rasterization: its scratch buffers and target prepared, the rasterizer's copy the CPU
// runs best (raster/copies.hpp) called, the tile written back or resolved. The rasterizer itself
// is raster/: exact integer edge functions on 4x4 blocks, the top-left rule, early depth test,
// perspective-correct interpolation, fragment batches packed for the fragment kernel, and the
// compositor (compositor_stage.hpp).
#include <algorithm>
#include <cstdlib>
#include <string>

#include "context_impl.hpp"
#include "raster/copies.hpp"

namespace smash::pipeline::detail {

const RasterCopy& raster_copy() {
    static const RasterCopy copy = [] {
        const char* want = std::getenv("SMASH_RASTER_ISA");
        const std::string cap = want ? want : "";
#if SMASH_MULTI_ISA
        if (cap.empty() && __builtin_cpu_supports("x86-64-v4"))
            return RasterCopy{isa_v4::rasterize, isa_v4::rows_to_packets, isa_v4::packets_to_rows,
                              isa_v4::setup_triangles};
        if ((cap.empty() || cap == "v3") && __builtin_cpu_supports("x86-64-v3"))
            return RasterCopy{isa_v3::rasterize, isa_v3::rows_to_packets, isa_v3::packets_to_rows,
                              isa_v3::setup_triangles};
#endif
        return RasterCopy{isa_base::rasterize, isa_base::rows_to_packets, isa_base::packets_to_rows,
                          isa_base::setup_triangles};
    }();
    return copy;
}

void raster_tile(ContextImpl& c, const Link& l, int tile, size_t nchunks, ThreadScratch& s, int thread) {
    Framebuffer& fb = c.fb;
    const int T = fb.tile_size();
    // After a clear of both buffers the tile is drawn in this thread's tile buffers (and written
    // back at the end); otherwise in the framebuffer.
    // Multisampled, the same for the tile's samples (in the thread's buffers, rows of T pixels, a
    // row per sample), written back and resolved at the end; or drawn in the framebuffer's
    // samples and resolved at the end.
    const int S = fb.samples();
    const bool local = fb.tile_cleared(tile);
    TileTarget target;
    if (local && S == 1) {
        s.tile_depth.resize(size_t(T) * size_t(T));
        s.tile_color.resize(4 * size_t(T) * size_t(T));
        fb.take_cleared_tile(tile, s.tile_color.data(), s.tile_depth.data(), T);
        target = {s.tile_depth.data(), size_t(T), s.tile_color.data(), 4 * size_t(T)};
    } else if (local) {
        s.tile_depth.resize(size_t(T) * size_t(T) * size_t(S));
        s.tile_color.resize(4 * size_t(T) * size_t(T) * size_t(S));
        fb.take_cleared_samples(tile, s.tile_color.data(), s.tile_depth.data(), T);
        const int x0 = (tile % fb.tiles_x()) * T, y0 = (tile / fb.tiles_x()) * T;
        // The resolved pixels are the framebuffer's (store_samples writes them); the rasterizer
        // reads and writes only the samples.
        target = {fb.depth(x0, y0), size_t(fb.width()), fb.color(x0, y0), 4 * size_t(fb.width())};
        target.sample_depth = s.tile_depth.data(), target.sample_color = s.tile_color.data();
        target.sample_stride = size_t(T);
        s.smask.resize(stage_lanes + block_lanes);
        s.sz.resize(size_t(stage_lanes + block_lanes) * size_t(S));
    }
    target.cleared = local;
    if (!local) {
        fb.resolve_tile(tile);
        fb.touch_tile(tile);
        const int x0 = (tile % fb.tiles_x()) * T, y0 = (tile / fb.tiles_x()) * T;
        target = {fb.depth(x0, y0), size_t(fb.width()), fb.color(x0, y0), 4 * size_t(fb.width())};
        if (S > 1) {
            target.sample_depth = fb.sample_depth(x0, y0, 0), target.sample_color = fb.sample_color(x0, y0, 0);
            target.sample_stride = size_t(fb.width());
            s.smask.resize(stage_lanes + block_lanes);
            s.sz.resize(size_t(stage_lanes + block_lanes) * size_t(S));
        }
    }
    const ShaderKernel& fk = *l.fragment;
    // The batch's SoA words; inputs the fragment shader never reads point at zeros.
    const int nin = fk.input_words(), nout = fk.output_words();
    if (int(s.in.size()) < nin) s.in.resize(nin);
    if (int(s.out.size()) < nout) s.out.resize(nout);
    // A block of slack past batch_lanes: a block's words are written 16 lanes wide.
    for (auto& w : s.in) w.resize(batch_lanes + block_lanes);
    for (auto& w : s.out) w.resize(batch_lanes + block_lanes);
    s.zeros.resize(batch_lanes + block_lanes, 0.0f);
    const size_t words8 = (l.interp.size() + 7) & ~size_t(7);
    for (auto* v : {&s.tri_a0, &s.tri_d1, &s.tri_d2}) v->resize(words8);
    s.tri_finite.resize(words8);
    s.in_ptr.assign(nin, s.zeros.data());
    for (int w : l.interp) s.in_ptr[w] = s.in[w].data();
    s.interp_dst.clear();
    for (int w : l.interp) s.interp_dst.push_back(s.in[w].data());
    s.deriv_dst.clear();
    for (const Link::Derivative& d : l.derivatives) {
        s.in_ptr[d.word] = s.in[d.word].data();
        s.deriv_dst.push_back(s.in[d.word].data());
    }
    s.out_ptr.resize(nout);
    for (int w = 0; w < nout; ++w) s.out_ptr[w] = s.out[w].data();
    // Staged lanes, and every pixel of the tile uncovered (flush keeps it so).
    for (auto* v : {&s.lam[0], &s.lam[1], &s.lam[2], &s.z}) v->resize(stage_lanes + block_lanes);
    s.pos.resize(stage_lanes + block_lanes);
    // (Multisampled: an owner per sample, rows of T per sample.)
    if (s.owner.size() < size_t(T) * size_t(T) * size_t(S)) s.owner.assign(size_t(T) * size_t(T) * size_t(S), no_lane);
    if (s.writer.size() < size_t(T) * size_t(T) * size_t(S)) s.writer.resize(size_t(T) * size_t(T) * size_t(S));
    s.nlanes = 0;
    s.nsegments = 0;
    s.mask.fill(0);

    raster_copy().rasterize(c, l, tile, nchunks, s, thread, target);
    if (local && S == 1) {
        fb.store_tile(tile, s.tile_color.data(), s.tile_depth.data(), T);
    } else if (local) {
        fb.store_samples(tile, s.tile_color.data(), s.tile_depth.data(), T);
    } else if (S > 1) {
        const int x0 = (tile % fb.tiles_x()) * T, y0 = (tile / fb.tiles_x()) * T;
        fb.resolve_samples(x0, y0, std::min(x0 + T, fb.width()) - 1, std::min(y0 + T, fb.height()) - 1);
    }
}

}  // namespace smash::pipeline::detail
