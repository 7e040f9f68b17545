// The rasterizer's entry, once per copy (raster/copies.hpp): a tile's TileJob from the context's
// state, its triangles in submission order set up 8 at a time, rasterized and flushed.
#pragma once

#include <algorithm>
#include <cstdint>

#include "blocks.hpp"
#include "context_impl.hpp"
#include "copies.hpp"
#include "front_first.hpp"
#include "setup.hpp"
#include "shade.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {

// The tile's triangles in submission order, set up 8 at a time, rasterized into the stage and
// flushed (raster_tile prepared the scratch buffers).
void rasterize(ContextImpl& c, const Link& l, int tile, size_t nchunks, ThreadScratch& s, int thread,
               const TileTarget& target) {
    Framebuffer& fb = c.fb;
    const int T = fb.tile_size();
    const int tx0 = (tile % fb.tiles_x()) * T, ty0 = (tile / fb.tiles_x()) * T;
    const int tx1 = std::min(tx0 + T, fb.width()) - 1, ty1 = std::min(ty0 + T, fb.height()) - 1;
    const Packing packing = !c.options.pack_fragments ? Packing::Blocks : l.quads ? Packing::Quads : Packing::Lanes;
    const CompositeState& cs = c.composite;
    // Depth is tested before shading where the shader passes depth and position through and no
    // fragment may be discarded after shading (the alpha test): a discarded one wrote no depth.
    const bool early = l.early_z && !cs.alpha_test;
    // Overdrawn lanes are dropped where lanes are packed singly, depth is tested early and a
    // fragment's colour does not depend on the pixel's (no blending); hidden triangles skipped
    // for Less and LEqual (the test loads 8 pixels of a row inside the tile).
    // Multisampled: the overdraw skip per sample (a lane is dropped once later lanes own all its
    // samples), and the hidden-triangle test against the depth of every sample of the box.
    const bool msaa = c.pattern.count > 1;
    const bool overdraw = c.options.skip_overdraw && early && packing == Packing::Lanes && !cs.blend.enabled;
    const bool hide = c.options.skip_hidden && early && c.depth_test &&
                      (c.func == DepthFunc::Less || c.func == DepthFunc::LEqual) && tx1 - tx0 + 1 >= 8;
    // The scissor rectangle inside the tile (empty rectangles give x0 > x1: nothing covered).
    int sx0 = tx0, sy0 = ty0, sx1 = tx1, sy1 = ty1;
    if (cs.scissor) {
        const int* r = cs.scissor_rect;
        sx0 = std::max(sx0, r[0]), sy0 = std::max(sy0, r[1]);
        sx1 = std::min<int64_t>(sx1, int64_t(r[0]) + r[2] - 1), sy1 = std::min<int64_t>(sy1, int64_t(r[1]) + r[3] - 1);
    }
    const float* constants = c.unit_copies[c.options.vertex_units][thread]->constants().data();
    TileJob job{
        .c = c,
        .l = l,
        .s = s,
        .constants = constants,
        .x0 = std::max(sx0, std::max(c.vp[0], 0)),
        .y0 = std::max(sy0, std::max(c.vp[1], 0)),
        .x1 = std::min(sx1, c.vp[0] + c.vp[2] - 1),
        .y1 = std::min(sy1, c.vp[1] + c.vp[3] - 1),
        .tx0 = tx0,
        .ty0 = ty0,
        .tx1 = tx1,
        .ty1 = ty1,
        .early = early,
        .test = c.depth_test,
        .packing = packing,
        .overdraw = overdraw,
        .hide = hide,
        .by_rows = !msaa && packing == Packing::Lanes && early && c.depth_test &&
                   (c.func == DepthFunc::Less || c.func == DepthFunc::LEqual),
        .interp_dst = s.interp_dst.data(),
        .deriv_dst = s.deriv_dst.data(),
        .target = target,
        .compositor = {.state = cs,
                       .target = target,
                       .tx0 = tx0,
                       .ty0 = ty0,
                       .tx1 = tx1,
                       .ty1 = ty1,
                       .sx0 = sx0,
                       .sy0 = sy0,
                       .sx1 = sx1,
                       .sy1 = sy1,
                       .func = c.func,
                       .late_test = !early && c.depth_test,
                       .depth_write = c.depth_write,
                       .samples = c.pattern.count},
        .pattern = c.pattern,
    };
    // Front faces first (ContextOptions::front_first), where the early test writes depth and each
    // pixel keeps the last fragment staged over it: exact, as only the nearest fragment (and of
    // equal ones the first, the last with LEqual: TileJob::break_ties) is left. Only where some
    // back face comes before a front face.
    const uint32_t front = c.front_ccw ? 0 : bin_swapped;
    const auto back_before_front = [&] {
        bool back = false;
        for (size_t i = 0; i < nchunks; ++i)
            for (const Binned& b : c.chunks[i]->bins[tile]) {
                if ((b.entry & bin_swapped) != front) back = true;
                else if (back) return true;
            }
        return false;
    };
    const bool reorder = c.options.front_first && overdraw && c.depth_test && c.depth_write &&
                         (c.func == DepthFunc::Less || c.func == DepthFunc::LEqual) && back_before_front();
    if (reorder) job.writer = s.writer.data();
    // Depth floors: binning's, against the depth buffer's regions as the pass begins (a tile
    // that holds the clear depth alone hides nothing).
    const bool floors = hide && c.floors != 0;
    SetupGroup group;
    uint32_t ids[8];
    uint32_t kept[256];  // a window of a bin: the entries this pass sets up
    uint64_t below = 0;
    for (int pass = 0; pass < (reorder ? 2 : 1); ++pass) {
        job.back_pass = pass == 1;
        const bool floored = floors && (pass == 1 || !target.cleared);
        if (floored) job.region_depths();
        // The triangles this pass rasterizes: all of them, or its faces.
        const auto take = [&](uint32_t e) { return !reorder || ((e & bin_swapped) == front) == (pass == 0); };
        int32_t first = 0;  // the chunk's first entry's submission number in the tile
        for (size_t i = 0; i < nchunks; ++i) {
            const Chunk& ch = *c.chunks[i];
            const auto& bin = ch.bins[tile];
            int n = 0;
            const auto run = [&] {
                job.setup(ch, ids, n, group);
                for (int t = 0; t < n; ++t) job.triangle(group, t);
                n = 0;
            };
            for (size_t k0 = 0; k0 < bin.size(); k0 += std::size(kept)) {
                const size_t k1 = std::min(bin.size(), k0 + std::size(kept));
                // The window's triangles of this pass above their floor, their vertex indices
                // fetched: a tile's triangles lie scattered over the index list.
                int nk = 0;
                for (size_t k = k0; k < k1; ++k) {
                    const Binned b = bin[k];
                    if (!take(b.entry)) continue;
                    if (floored && job.below_floor(b.floor)) {
                        ++below;
                        continue;
                    }
                    __builtin_prefetch(c.triangle_indices(ch, b.entry));
                    kept[nk++] = uint32_t(k);
                }
                for (int j = 0; j < nk; ++j) {
                    // The vertices 8 triangles on, whose loads would otherwise stall their set-up.
                    if (j + 8 < nk)
                        for (uint32_t ref : c.triangle(ch, bin[kept[j + 8]].entry).v)
                            if (!(ref & clip_ref)) __builtin_prefetch(c.verts.win.data() + ref);
                    ids[n] = bin[kept[j]].entry, group.order[n] = first + int32_t(kept[j]);
                    if (++n == 8) run();
                }
            }
            if (n) run();
            first += int32_t(bin.size());
        }
    }
    s.stats.triangles_hidden += below;
    s.stats.triangles_below_floor += below;
    job.flush();
}

}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
