// The configurations startup runs, the children's results by scene and configuration, and the
// tables printed from them.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "options.hpp"
#include "run_child.hpp"

namespace smash::startup {

using Env = std::vector<std::pair<std::string, std::string>>;

// The configurations, in the order startup.cpp lists them (rows and ratios refer to them by these).
enum ConfigId {
    empty_auto,
    empty_full,
    empty_quick,
    empty_interpret,
    warm,
    files_empty,
    files_warm,
    lp_cold,
    lp_warm,
    config_count
};

struct Config {
    std::string name;   // the row's label
    std::string child;  // the executable beside startup
    Env env;
    std::vector<std::string> args;  // after the scene, size and threads
    bool fresh_cache = false;       // a new, empty SMASH_CACHE_DIR for each run
    bool smash = true;              // else llvmpipe
};

struct Results {
    std::map<std::pair<peer::Shading, std::string>, std::vector<ChildResult>> frames;  // by scene, config name
    std::vector<ChildResult> spawn;                                                    // startup_null
    std::vector<ChildResult> spawn_llvm;                                               // startup_null_llvm
    std::vector<ChildResult> compiles;                                                 // startup_child_smash --compile
};

// machine: the header's lines (date, CPU, first-touch cost), printed first.
void print_summary(const Options& o, const std::vector<Config>& configs, const Results& r);

}  // namespace smash::startup
