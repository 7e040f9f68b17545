// The stage's flush: the staged lanes interpolated, shaded by the fragment kernel a batch at a
// time, and each shaded batch handed to the compositor (compositor_stage.hpp) in lane order.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

#include "compositor_stage.hpp"
#include "interpolate.hpp"
#include "overdraw.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// Shades the staged lanes a kernel batch at a time and composites them in lane order (=
// submission order inside this tile).
void TileJob::flush() {
    if (s.nlanes == 0) return;
    Stats& st = s.stats;
    const uint64_t shaded_before = st.fragments_shaded;
    if (overdraw)
        if (const int dropped = keep_owned()) {
            st.fragments_overdrawn += uint64_t(dropped);
            drop_overdrawn();
        }
    const float* cr = s.out_ptr[l.color_out];
    const float* cg = s.out_ptr[l.color_out + 1];
    const float* cb = s.out_ptr[l.color_out + 2];
    const float* ca = l.color_width == 4 ? s.out_ptr[l.color_out + 3] : nullptr;
    const float* moved = l.pos_passthrough ? nullptr : s.out_ptr[l.pos_out];
    size_t seg = 0;
    const size_t last_word = std::max<size_t>(l.interp.size(), 1) - 1;
    // Segment k's lanes end where the next begins, the last one's at nlanes.
    const auto end_of = [&](size_t k) { return k + 1 < size_t(s.nsegments) ? s.segments[k + 1].begin : s.nlanes; };
    for (int base = 0; base < s.nlanes; base += batch_lanes) {
        const int end = std::min(s.nlanes, base + batch_lanes);
        const size_t n = size_t(end - base);
        // The segments inside [base, end): a triangle's run may straddle two batches.
        for (; seg < size_t(s.nsegments); ++seg) {
            const int a = s.segments[seg].begin;
            const int b = end_of(seg);
            // The words of the triangle two segments on, which lie scattered over the vertex
            // store (an empty segment's, all of whose lanes were overdrawn, are not read).
            if (const size_t k = seg + 2; k < size_t(s.nsegments) && s.segments[k].begin < end_of(k))
                for (const float* p : s.segments[k].w.attr) __builtin_prefetch(p), __builtin_prefetch(p + last_word);
            interpolate(s.segments[seg].w, std::max(a, base), std::min(b, end), base);
            if (b > end) break;
        }
        s.in_ptr[l.depth_in] = s.z.data() + base;
        s.in_ptr[l.pos_in] = reinterpret_cast<const float*>(s.pos.data()) + base;
        const uint32_t* mask = s.mask.data() + base / 32;
        jit::KernelCounters skipped;
        st.lanes_loop_limited += l.fragment->run(s.in_ptr.data(), s.out_ptr.data(), n, constants, mask, &skipped);
        st.octaves_skipped += skipped.octaves_skipped;
        ++st.fragment_kernel_calls;
        st.lanes_shaded += n;
        for (size_t word = 0; word < (n + 31) / 32; ++word) st.fragments_shaded += std::popcount(mask[word]);
        const float* z = l.depth_out >= 0 ? s.out_ptr[l.depth_out] : s.z.data() + base;
        const bool msaa = pattern.count > 1;
        const float* sz =
            msaa && !early && l.depth_out < 0 ? s.sz.data() + size_t(base) * size_t(pattern.count) : nullptr;
        const ShadedBatch batch{.n = n,
                                .mask = mask,
                                .pos = s.pos.data() + base,
                                .moved = moved,
                                .z = z,
                                .rgba = {cr, cg, cb, ca},
                                .smask = msaa ? s.smask.data() + base : nullptr,
                                .sz = sz};
        compositor.composite(batch, st);
    }
    // Every fragment shaded had its words interpolated (those the shader reads).
    const uint64_t shaded = st.fragments_shaded - shaded_before;
    st.interpolations += shaded * l.interp.size();
    st.interpolations_skipped += shaded * size_t(l.interp_words - int(l.interp.size()));
    s.nlanes = 0;
    s.nsegments = 0;
    s.mask.fill(0);
    if (overdraw) std::fill(s.owner.begin(), s.owner.end(), no_lane);
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
