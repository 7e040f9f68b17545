// Runs one startup child with its environment and reads its report (report.hpp): the figures by
// name, and its spans from the parent's spawn instant.
#pragma once

#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "child_process.hpp"
#include "report.hpp"

namespace smash::startup {

struct ChildResult {
    bool ok = false;
    std::string why;  // when not ok
    std::map<std::string, double> figure;
    double first_pixel_ms = 0;  // spawn instant to first pixel
    double load_ms = 0;         // spawn instant to the preinit stamp: exec and the dynamic loader
    double init_ms = 0;         // preinit stamp to main: the libraries' static constructors
    double get(const std::string& name) const {
        auto it = figure.find(name);
        return it == figure.end() ? 0 : it->second;
    }
};

// env: variables to set ("" value: unset). They are set in this process around the spawn (one
// thread), so that bench/peer's run_capture, which passes environ, can spawn.
inline ChildResult run_child(const std::vector<std::string>& argv,
                             const std::vector<std::pair<std::string, std::string>>& env) {
    for (const auto& [k, v] : env) v.empty() ? unsetenv(k.c_str()) : setenv(k.c_str(), v.c_str(), 1);
    ChildResult r;
    std::string out;
    int rc = 0;
    const int64_t spawn_ns = now_ns();  // run_capture makes a pipe, then spawns: microseconds
    const bool ran = peer::run_capture(argv, out, rc, false);
    for (const auto& [k, v] : env) unsetenv(k.c_str());
    if (!ran || rc != 0) {
        r.why = argv[0] + (ran ? " exited with " + std::to_string(rc) : std::string(" could not be run"));
        return r;
    }
    std::istringstream lines(out);
    std::map<std::string, int64_t> instant;
    for (std::string name, value; lines >> name >> value;) {
        if (name.size() > 3 && name.compare(name.size() - 3, 3, "_ns") == 0) instant[name] = std::stoll(value);
        else r.figure[name] = std::stod(value);
    }
    if (!instant.count("main_ns")) {
        r.why = argv[0] + std::string(" reported no main_ns");
        return r;
    }
    if (instant.count("first_pixel_ns")) r.first_pixel_ms = ms_between(spawn_ns, instant["first_pixel_ns"]);
    if (instant["preinit_ns"] > 0) {
        r.load_ms = ms_between(spawn_ns, instant["preinit_ns"]);
        r.init_ms = ms_between(instant["preinit_ns"], instant["main_ns"]);
    } else {
        r.load_ms = ms_between(spawn_ns, instant["main_ns"]);
    }
    r.ok = true;
    return r;
}

}  // namespace smash::startup
