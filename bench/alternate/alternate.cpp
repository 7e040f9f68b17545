// alternate: one setting of smash against another on the peer scene's frames (docs/peer-scene.md),
// alternated in one process. Each round renders A's frames, then B's (the order swapped every other
// round), and reports both medians and their ratio; at the end the medians of the rounds' times
// and of their ratios. On a machine whose speed swings from minute to minute, the ratio of
// neighbouring runs holds still where separate processes' times do not.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "peer_cli.hpp"
#include "peer_scene.hpp"
#include "smash_peer.hpp"

using namespace smash;
using namespace smash::peer;

namespace {

struct Options {
    int frames = 8, warmup = 2, rounds = 12, threads = 1;
    std::string scene = "phong", vary = "front-first", tier = "accurate";
};

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("one setting of smash against another on the peer scene's frames, alternated in one process",
                 "alternate");
    add_frames(app, o.frames, 1, o.warmup, 0);
    app.add_option("--rounds", o.rounds, "rounds, each rendering A and then B, or B and then A (default 12)")
        ->check(CLI::Range(1, 1000));
    app.add_option("--threads", o.threads, "smash's threads (default 1)")->check(CLI::Range(1, 1024));
    app.add_option("--scene", o.scene, "the scene (default phong)")->check(CLI::IsMember({"phong", "marble"}));
    app.add_option("--tier", o.tier, "the smash tier (default accurate)")->check(CLI::IsMember({"accurate", "fast"}));
    app.add_option("--vary", o.vary,
                   "what differs: front-first (A: ContextOptions::front_first off, B: on) or samples (A: 1 "
                   "sample, B: 4x MSAA); default front-first")
        ->check(CLI::IsMember({"front-first", "samples"}));
    parse_or_exit(app, argc, argv);
    return o;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse(argc, argv);
    const PeerScene scene = make_peer_scene();
    SmashRenderer smash(scene);
    const Shading shading = o.scene == "marble" ? Shading::marble : Shading::phong;
    const bool samples = o.vary == "samples";
    std::printf("alternate: the peer scene's %s frame (%dx%d, %d triangles), %s tier, %d thread(s); A: %s, B: %s; "
                "%d rounds of %d warm-up + %d timed frames each\n",
                o.scene.c_str(), scene.width, scene.height, scene.triangle_count(), o.tier.c_str(), o.threads,
                samples ? "1 sample" : "front_first off", samples ? "4x MSAA" : "front_first on", o.rounds, o.warmup,
                o.frames);
    std::vector<double> a, b, ratio;
    for (int round = 0; round < o.rounds; ++round) {
        double ms[2];
        for (int k = 0; k < 2; ++k) {
            const int v = (round + k) % 2;  // A first in even rounds
            smash.set_front_first(samples || v == 1);
            smash.set_samples(samples && v == 1 ? 4 : 1);
            Image img;
            ms[v] = smash.render(shading, o.threads, o.tier == "fast", img, o.frames, o.warmup).median_ms;
        }
        a.push_back(ms[0]), b.push_back(ms[1]), ratio.push_back(ms[1] / ms[0]);
        std::printf("round %3d  A %8.2f ms  B %8.2f ms  B/A %.3f\n", round + 1, ms[0], ms[1], ms[1] / ms[0]);
        std::fflush(stdout);
    }
    std::printf("median of the rounds: A %.2f ms, B %.2f ms; median B/A %.3f (rounds %.3f-%.3f)\n", median(a),
                median(b), median(ratio), *std::min_element(ratio.begin(), ratio.end()),
                *std::max_element(ratio.begin(), ratio.end()));
    return 0;
}
