// The command lines of the peer programs (peer, peer_llvmpipe, peer_vulkan, time_vs_error), read by
// CLI11 as smash's tools read theirs (tools/cli.hpp): the options they share are declared once
// here, each program adds its own, and a bad value or unknown option is exit 2 naming it.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli.hpp"  // tools/cli.hpp (on the include path): wrap, format_help, parse

namespace smash::peer {

// --frames N (at least `least`) and --warmup N (at least `least_warmup`) frames per configuration.
inline void add_frames(CLI::App& app, int& frames, int least, int& warmup, int least_warmup) {
    app.add_option("--frames", frames,
                   "timed frames per configuration, the median is reported (at least " + std::to_string(least) +
                       "; default " + std::to_string(frames) + ")")
        ->check(CLI::Range(least, 100000).description(""))
        ->type_name("N");
    app.add_option("--warmup", warmup, "untimed frames first (default " + std::to_string(warmup) + ")")
        ->check(CLI::Range(least_warmup, 1000).description(""))
        ->type_name("N");
}

// --threads 1,2: the thread counts to time.
inline void add_threads(CLI::App& app, std::vector<int>& threads) {
    app.add_option("--threads", threads, "thread counts, comma-separated (default 1,2)")
        ->delimiter(',')
        ->check(CLI::Range(1, 1024).description(""))
        ->type_name("1,2");
}

// --reference-threads N: threads of the double-precision reference (0: all).
inline void add_reference_threads(CLI::App& app, int& threads) {
    app.add_option("--reference-threads", threads, "threads of the double-precision reference (0: all; default 0)")
        ->check(CLI::Range(0, 1024).description(""))
        ->type_name("N");
}

// --no-llvmpipe, --no-vulkan: leave out llvmpipe, or SwiftShader and lavapipe.
inline void add_peer_choice(CLI::App& app, std::vector<std::string>& peers) {
    app.add_flag_callback(
        "--no-llvmpipe", [&peers] { std::erase(peers, "llvmpipe"); }, "leave out llvmpipe");
    app.add_flag_callback(
        "--no-vulkan",
        [&peers] {
            std::erase(peers, "swiftshader");
            std::erase(peers, "lavapipe");
        },
        "leave out SwiftShader and lavapipe");
}

// Parses, or exits: 0 after --help, 2 after a bad command line (naming the option).
inline void parse_or_exit(CLI::App& app, int argc, char** argv) {
    tools::format_help(app, 26);
    if (const std::optional<int> rc = tools::parse(app, argc, argv)) std::exit(*rc);
}

}  // namespace smash::peer
