// One draw: vertex units on batches of vertices, then triangle setup and binning by chunks of
// triangles, then rasterization, shading and compositing by screen tiles. Each phase runs on the
// thread pool; tiles are disjoint and take triangles in submission order, so frames are
// bit-identical for any number of threads.
#include <algorithm>
#include <chrono>
#include <memory_resource>
#include <numeric>

#include "context_impl.hpp"
#include "depth_floor.hpp"
#include "prefetch.hpp"
#include "raster/copies.hpp"
#include "smash/error.hpp"

namespace smash::pipeline::detail {

namespace {

constexpr size_t chunk_triangles = 2048;
// A chunk's room: its bins' headers (one vector a tile: 16 KiB at 1080p, 64 KiB at 4K) and 48 KiB
// for the rest, which holds an indexed mesh of small triangles (their bin entries as the bins grow,
// ~20 KiB) or a listed chunk's triangles (24 KiB) and theirs; what outgrows it comes from the heap.
// 32 chunks share one block, and a first frame pays a 2 MiB page fault for each 2 MiB of it its
// chunks begin in: 100 000 triangles at 1080p fill 2 pages instead of the 4 of 128 KiB rooms.
constexpr size_t chunk_rest = size_t(48) << 10, chunks_per_block = 32;
size_t chunk_room(int tiles) {
    const size_t bytes = size_t(tiles) * sizeof(std::pmr::vector<uint32_t>) + chunk_rest;
    return (bytes + 4095) / 4096 * 4096;
}

WindowTransform window_transform(const ContextImpl& c) {
    WindowTransform t;
    t.hw = 0.5f * float(c.vp[2]);
    t.hh = 0.5f * float(c.vp[3]);
    t.cx = float(c.vp[0]) + t.hw;
    t.cy = float(c.vp[1]) + t.hh;
    t.zs = 0.5f * (c.depth_far - c.depth_near);
    t.zc = 0.5f * (c.depth_near + c.depth_far);
    // |x_ndc| <= g keeps |x_w| <= |c| + g*h within the guard band, with a pixel to spare.
    t.gx = (guard_pixels - 1.0f - std::fabs(t.cx)) / t.hw;
    t.gy = (guard_pixels - 1.0f - std::fabs(t.cy)) / t.hh;
    t.zmin = std::min(c.depth_near, c.depth_far);
    t.zmax = std::max(c.depth_near, c.depth_far);
    return t;
}

using clock_type = std::chrono::steady_clock;

size_t triangle_count(Primitive mode, int count) {
    if (mode == Primitive::Triangles) return size_t(count) / 3;
    return count >= 3 ? size_t(count) - 2 : 0;
}

}  // namespace

Chunk& ContextImpl::new_chunk(int tiles) {
    const size_t slot = chunks.size() % chunks_per_block, size = chunk_room(tiles);
    if (slot == 0) chunk_memory.emplace_back(chunks_per_block * size);
    std::byte* room = chunk_memory.back().data() + slot * size;
    chunks.push_back(std::make_unique<Chunk>(std::span(room, size), tiles));
    return *chunks.back();
}

void ContextImpl::draw(Primitive mode, const std::vector<Source>& src, size_t nverts, size_t base, int count,
                       const uint32_t* indices) {
    const auto start = clock_type::now();
    Link& l = link();
    // Constant registers: every attribute's current value, loaded into each copy of each unit.
    // The units hold the textures' uploads they load until their next draw: a texture reloaded
    // or destroyed meanwhile is freed then.
    const int nv = options.vertex_units;
    for (int d = 0; d <= nv; ++d) {
        const ShaderKernel& k = d < nv ? l.vertex_kernels[d] : *l.fragment;
        for (ShadingUnit* u : unit_copies[d]) k.load_uniforms(u->constants());
    }
    ++stats.draws;
    const size_t ntris = triangle_count(mode, count);
    if (ntris == 0) return;
    const WindowTransform wt = window_transform(*this);

    PhaseTimes& pt = times;
    ++pt.draws;
    auto phase = clock_type::now();
    pt.busy_ms[PhaseTimes::vertex] += shade_vertices(*this, l, src, nverts, wt);
    pt.wall_ms[PhaseTimes::vertex] += ms_since(phase);
    stats.vertices_shaded += nverts;
    stats.vertex_words_skipped += nverts * size_t(l.skipped_words);

    bool drawn_on = false;  // some tile holds more than the clear values
    for (int t = 0; t < fb.tiles() && !drawn_on; ++t) drawn_on = !fb.tile_cleared(t);
    floors = 0;
    if (options.skip_hidden && depth_test && (func == DepthFunc::Less || func == DepthFunc::LEqual) && l.early_z &&
        !composite.alpha_test) {
        if (drawn_on) floors = floor_ccw | floor_cw;
        else if (cull == CullMode::None && options.front_first) floors = front_ccw ? floor_cw : floor_ccw;
    }
    // Bin entries of indexed triangles name them by number (ContextImpl::triangle).
    draw_indices = mode == Primitive::Triangles ? indices : nullptr;
    draw_base = base;
    const int tiles = fb.tiles();
    const size_t nchunks = (ntris + chunk_triangles - 1) / chunk_triangles;
    while (chunks.size() < nchunks) new_chunk(tiles);
    phase = clock_type::now();
    pt.busy_ms[PhaseTimes::setup] += pool.run(nchunks, [&](size_t i, int) {
        Chunk& ch = *chunks[i];
        // The bins this chunk filled last draw, which the rasterizing threads then read: this
        // draw's entries of a mesh drawn again go to the same tiles (2-3% of a two-thread peer
        // frame, nothing at one thread: draws alternated with and without it, 2026-12-21).
        for (uint32_t t : ch.used_tiles) prefetch_for_write(ch.bins[t].data(), ch.bins[t].size() * sizeof(Binned));
        for (uint32_t t : ch.used_tiles) ch.bins[t].clear();
        ch.used_tiles.clear();
        ch.tris.clear();
        ch.clip.clear();
        ch.stats = Stats();
        const size_t first = i * chunk_triangles;
        raster_copy().setup_triangles(*this, l, wt, ch, mode, first, std::min(chunk_triangles, ntris - first), base,
                                      indices);
    });
    pt.wall_ms[PhaseTimes::setup] += ms_since(phase);

    // Tiles with work, the busiest first (the order only balances threads; results do not depend on it).
    tile_load.assign(tiles, 0);
    for (size_t i = 0; i < nchunks; ++i) {
        Chunk& ch = *chunks[i];
        for (uint32_t t : ch.used_tiles) tile_load[t] += uint32_t(ch.bins[t].size());
        stats += ch.stats;
    }
    // A tile outside the scissor rectangle is not visited (counted with the empty ones).
    const auto meets_scissor = [&](int t) {
        if (!composite.scissor) return true;
        const int T = fb.tile_size(), x0 = (t % fb.tiles_x()) * T, y0 = (t / fb.tiles_x()) * T;
        const int* r = composite.scissor_rect;
        return r[2] > 0 && r[3] > 0 && int64_t(x0) + T > r[0] && int64_t(r[0]) + r[2] > x0 && int64_t(y0) + T > r[1] &&
               int64_t(r[1]) + r[3] > y0;
    };
    tile_order.clear();
    for (int t = 0; t < tiles; ++t)
        if (tile_load[t] && meets_scissor(t)) tile_order.push_back(uint32_t(t));
    std::stable_sort(tile_order.begin(), tile_order.end(),
                     [&](uint32_t a, uint32_t b) { return tile_load[a] > tile_load[b]; });
    stats.tiles_empty += size_t(tiles) - tile_order.size();
    stats.tiles_visited += tile_order.size();

    phase = clock_type::now();
    pt.busy_ms[PhaseTimes::raster] += pool.run(tile_order.size(), [&](size_t i, int thread) {
        raster_tile(*this, l, int(tile_order[i]), nchunks, scratch[thread], thread);
    });
    pt.wall_ms[PhaseTimes::raster] += ms_since(phase);
    for (ThreadScratch& s : scratch) {
        stats += s.stats;
        s.stats = Stats();
    }
    pt.draw_ms += ms_since(start);
}

}  // namespace smash::pipeline::detail
