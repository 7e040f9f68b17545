// The startup parent's command line. A bad option exits 2 with the reason and the usage.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "peer_scene.hpp"

namespace smash::startup {

struct Options {
    int rounds = 10, threads = 1, width = 1920, height = 1080;  // PEER_SCENE's size
    std::vector<peer::Shading> scenes{peer::Shading::phong, peer::Shading::marble};
};

[[noreturn]] inline void usage(const std::string& why) {
    std::fprintf(stderr,
                 "startup: %s\n"
                 "usage: startup [--rounds N] [--scene phong|marble|both] [--threads T] [--width W] [--height H]\n"
                 "  --rounds N   every configuration runs once per round, in turn (default 10)\n"
                 "  --threads T  smash's threads and llvmpipe's LP_NUM_THREADS (default 1)\n"
                 "  --width W, --height H  the frame (default 1920x1080, PEER_SCENE's)\n",
                 why.c_str());
    std::exit(2);
}

inline int positive(const std::string& flag, const char* text, int max) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (!*text || *end || v < 1 || v > max)
        usage(flag + " takes an integer from 1 to " + std::to_string(max) + ", not '" + text + "'");
    return int(v);
}

inline Options parse_options(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&] {
            if (i + 1 >= argc) usage(a + " needs a value");
            return argv[++i];
        };
        if (a == "--rounds") o.rounds = positive(a, value(), 100000);
        else if (a == "--threads") o.threads = positive(a, value(), 256);
        else if (a == "--width") o.width = positive(a, value(), 16384);
        else if (a == "--height") o.height = positive(a, value(), 16384);
        else if (a == "--scene") {
            const std::string s = value();
            if (s == "phong") o.scenes = {peer::Shading::phong};
            else if (s == "marble") o.scenes = {peer::Shading::marble};
            else if (s != "both") usage("--scene takes phong, marble or both, not '" + s + "'");
        } else if (a == "--help" || a == "-h") usage("process start to first pixel, smash against llvmpipe");
        else usage("unknown option '" + a + "'");
    }
    return o;
}

}  // namespace smash::startup
