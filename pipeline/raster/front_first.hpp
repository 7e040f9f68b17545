// Front faces first (ContextOptions::front_first, rasterize.hpp): the submission order of a tile's
// front faces and back faces where they tie in depth, kept across the flushes inside the tile.
#pragma once

#include <algorithm>
#include <cstdint>

#include "context_impl.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// A pixel's samples lie in rows of the tile, one per sample (ThreadScratch::owner).
bool TileJob::came_first(int x, int y, int32_t order, int sample) const {
    const size_t T = size_t(c.fb.tile_size()), S = size_t(pattern.count);
    const size_t at = (size_t(y - ty0) * S + size_t(sample)) * T + size_t(x - tx0);
    int32_t w = -1;  // a back face's, or one before the tile's triangles: no tie to break
    if (const int32_t lane = s.owner[at]; lane != no_lane) {
        // The owner's segment: the last one beginning at or before it.
        const ThreadScratch::Segment* const first = s.segments.data();
        const auto* seg =
            std::upper_bound(first, first + s.nsegments, lane, [](int32_t l, const auto& g) { return l < g.begin; });
        w = seg[-1].order;
    } else if (writers_kept) {
        w = writer[at];
    }
    return w > order;
}

// Before a flush inside the tile (which forgets the owners): each owned pixel's (sample's) writer.
void TileJob::keep_writers() {
    const size_t T = size_t(c.fb.tile_size()), S = size_t(pattern.count);
    if (!writers_kept) std::fill_n(writer, T * T * S, -1), writers_kept = true;
    for (int k = 0; k < s.nsegments; ++k) {
        const ThreadScratch::Segment& seg = s.segments[size_t(k)];
        const int end = k + 1 < s.nsegments ? s.segments[size_t(k) + 1].begin : s.nlanes;
        for (int lane = seg.begin; lane < end; ++lane) {
            const uint32_t p = s.pos[size_t(lane)];
            const size_t row = size_t((p >> 16) - uint32_t(ty0)) * S * T + ((p & 0xffffu) - uint32_t(tx0));
            for (size_t j = 0; j < S; ++j)
                if ((S == 1 || (s.smask[size_t(lane)] >> j & 1)) && s.owner[row + j * T] == lane)
                    writer[row + j * T] = seg.order;
        }
    }
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
