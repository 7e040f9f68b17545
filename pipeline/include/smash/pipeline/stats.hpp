// Counters of the work a draw did and the work it skipped (docs/architecture.md, "Skip what the
// scene does not need"): the C API's SmStats with a sum and a printer.
#pragma once

#include <cstdint>
#include <string>

#include "smash/sm.h"

namespace smash::pipeline {

struct Stats : SmStats {
    Stats() : SmStats{} {}
    Stats& operator+=(const Stats& o);
};

// One "name value" line per counter.
std::string to_string(const Stats& s);

// Where draws spent their time, summed over draws until Context::reset_timings(): each phase's
// wall time (from the phase's start to its last item's end, on the calling thread) and its
// threads' busy time (each thread's time from taking its first item to finding none left,
// summed over threads), in milliseconds. threads x wall - busy is what the threads waited: to
// wake, or for the phase's last item. Measured with two clock reads per phase and thread.
struct PhaseTimes {
    enum Phase { vertex, setup, raster, resolve, phases };
    static constexpr const char* names[phases] = {"vertex", "setup", "raster", "resolve"};
    double wall_ms[phases] = {}, busy_ms[phases] = {};
    double draw_ms = 0;  // the draws' whole wall time (the phases and what runs between them)
    uint64_t draws = 0;  // the draws measured: those with a triangle
    PhaseTimes& operator+=(const PhaseTimes& o);
};

// A "phase wall_ms busy_ms" line per phase, then "draws" and "draw_ms".
std::string to_string(const PhaseTimes& t);

}  // namespace smash::pipeline
