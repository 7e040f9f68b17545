#include "smash/pipeline/stats.hpp"

#include <sstream>

namespace smash::pipeline {

// The counters, listed once.
// clang-format off
#define SMASH_STATS(X)                                                                                   \
    X(draws) X(vertices_shaded) X(vertex_words_skipped) X(triangles_in) X(triangles_nonfinite)           \
    X(triangles_offscreen) X(triangles_zero_area) X(triangles_culled) X(triangles_no_samples)             \
    X(triangles_clipped) X(triangles_from_clipping) X(triangles_binned) X(bin_entries) X(tiles_visited)   \
    X(tiles_empty) X(tile_clears_skipped) X(triangles_hidden) X(blocks_tested) X(blocks_shaded) X(fragments_covered) X(fragments_early_z_rejected)   \
    X(fragments_overdrawn) X(fragments_shaded) X(lanes_shaded) X(fragment_kernel_calls) X(fragments_depth_failed)                \
    X(fragments_written) X(interpolations) X(interpolations_skipped) X(lanes_loop_limited)   \
    X(octaves_skipped) X(blocks_all_samples) X(samples_written) X(triangles_below_floor)
// clang-format on

static_assert(sizeof(SmStats) == 34 * sizeof(uint64_t), "SMASH_STATS must list every SmStats field");

Stats& Stats::operator+=(const Stats& o) {
#define SMASH_ADD(f) f += o.f;
    SMASH_STATS(SMASH_ADD)
#undef SMASH_ADD
    return *this;
}

std::string to_string(const Stats& s) {
    std::ostringstream out;
#define SMASH_PRINT(f) out << #f << ' ' << s.f << '\n';
    SMASH_STATS(SMASH_PRINT)
#undef SMASH_PRINT
    return out.str();
}

PhaseTimes& PhaseTimes::operator+=(const PhaseTimes& o) {
    for (int p = 0; p < phases; ++p) wall_ms[p] += o.wall_ms[p], busy_ms[p] += o.busy_ms[p];
    draw_ms += o.draw_ms;
    draws += o.draws;
    return *this;
}

std::string to_string(const PhaseTimes& t) {
    std::ostringstream out;
    for (int p = 0; p < PhaseTimes::phases; ++p)
        out << PhaseTimes::names[p] << ' ' << t.wall_ms[p] << ' ' << t.busy_ms[p] << '\n';
    out << "draws " << t.draws << "\ndraw_ms " << t.draw_ms << '\n';
    return out.str();
}

}  // namespace smash::pipeline
