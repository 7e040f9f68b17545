// Counters of the work a draw did and the work it skipped (docs/architecture.md, "Skip what the
// scene does not need"): the C API's SmStats with a sum and a printer.
#pragma once

#include <string>

#include "smash/sm.h"

namespace smash::pipeline {

struct Stats : SmStats {
    Stats() : SmStats{} {}
    Stats& operator+=(const Stats& o);
};

// One "name value" line per counter.
std::string to_string(const Stats& s);

}  // namespace smash::pipeline
