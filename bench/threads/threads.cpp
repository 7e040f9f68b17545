// threads: one thread against two on the peer scene's frames (docs/peer-scene.md), and where the
// second thread's time goes. One thread runs once on each CPU the process may use (pinned), so
// that CPUs of unequal speed (virtual CPUs whose hosts differ) show; then two threads, unpinned.
// Every round runs each configuration once, in turn. Printed per configuration: the median frame
// and, per frame, each phase's wall time and its threads' waits (threads x wall - busy:
// Context::timings()). Then the speed-up of two threads over one on each CPU, and against the
// two CPUs' own speeds: 1 / (1/t_a + 1/t_b) is the frame two threads would take with the work
// split perfectly between CPUs of those speeds, so frame(2) against it is the parallel
// efficiency, whatever the CPUs' speeds.
#include <sched.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <smash/pipeline/stats.hpp>

#include "peer_cli.hpp"
#include "peer_scene.hpp"
#include "smash_peer.hpp"

using namespace smash;
using namespace smash::peer;

namespace {

struct Options {
    int frames = 30, warmup = 3, rounds = 3;
    std::string only_scene, tier = "accurate";
};

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("one thread (on each CPU) against two on the peer scene's frames, and where the time goes", "threads");
    add_frames(app, o.frames, 1, o.warmup, 0);
    app.add_option("--rounds", o.rounds, "every configuration runs once per round, in turn (default 3)")
        ->check(CLI::Range(1, 1000));
    app.add_option("--scene", o.only_scene, "one scene only")->check(CLI::IsMember({"phong", "marble"}));
    app.add_option("--tier", o.tier, "the smash tier (default accurate)")->check(CLI::IsMember({"accurate", "fast"}));
    parse_or_exit(app, argc, argv);
    return o;
}

struct Config {
    std::string name;
    int threads;
    int cpu;  // -1: not pinned
};

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse(argc, argv);
    cpu_set_t all;
    if (sched_getaffinity(0, sizeof all, &all) != 0) {
        std::perror("threads: sched_getaffinity");
        return 1;
    }
    std::vector<Config> configs;
    // At most 8 CPUs tried alone (the first the process may use).
    for (int cpu = 0; cpu < CPU_SETSIZE && configs.size() < 8; ++cpu)
        if (CPU_ISSET(cpu, &all)) configs.push_back({"1 thread, CPU " + std::to_string(cpu), 1, cpu});
    configs.push_back({"2 threads", 2, -1});
    const PeerScene scene = make_peer_scene();
    SmashRenderer smash(scene);
    const bool fast = o.tier == "fast";
    std::printf("threads: the peer scene (%dx%d, %d triangles), %s tier, %d warm-up + %d timed frames per row, "
                "%d rounds\n",
                scene.width, scene.height, scene.triangle_count(), o.tier.c_str(), o.warmup, o.frames, o.rounds);
    std::printf("per frame, ms: each phase's wall time, and (wait) its threads' time not in its items: "
                "threads x wall - busy\n");
    // Per scene, per configuration: each round's median frame.
    std::map<std::string, std::vector<std::vector<double>>> medians;
    for (int round = 0; round < o.rounds; ++round) {
        std::printf("\n==== round %d of %d\n%-7s %-18s %8s", round + 1, o.rounds, "scene", "configuration", "frame");
        for (const char* n : pipeline::PhaseTimes::names) std::printf(" %8s %6s", n, "wait");
        std::printf(" %8s\n", "other");
        for (Shading shading : {Shading::phong, Shading::marble}) {
            const std::string name = shading_name(shading);
            if (!o.only_scene.empty() && o.only_scene != name) continue;
            auto& per = medians[name];
            per.resize(configs.size());
            // The start rotated each round, so that no configuration always follows another.
            for (size_t k = 0; k < configs.size(); ++k) {
                const size_t i = (k + size_t(round)) % configs.size();
                const Config& cf = configs[i];
                cpu_set_t one;
                CPU_ZERO(&one);
                CPU_SET(cf.cpu, &one);
                // The context's workers inherit the creating thread's CPUs: two threads run unpinned.
                if (sched_setaffinity(0, sizeof(cpu_set_t), cf.cpu >= 0 ? &one : &all) != 0) {
                    std::perror("threads: sched_setaffinity");
                    return 1;
                }
                Image img;
                const SmashTiming t = smash.render(shading, cf.threads, fast, img, o.frames, o.warmup);
                sched_setaffinity(0, sizeof all, &all);
                per[i].push_back(t.median_ms);
                const pipeline::PhaseTimes& p = t.phases;
                const double f = double(std::max(1, t.frames));
                std::printf("%-7s %-18s %8.2f", name.c_str(), cf.name.c_str(), t.median_ms);
                double phases_ms = 0;
                for (int ph = 0; ph < pipeline::PhaseTimes::phases; ++ph) {
                    phases_ms += p.wall_ms[ph];
                    std::printf(" %8.2f %6.2f", p.wall_ms[ph] / f, (cf.threads * p.wall_ms[ph] - p.busy_ms[ph]) / f);
                }
                // The frame's rest: the clear, the draw between its phases (uniforms, binning's
                // tile order), finish.
                std::printf(" %8.2f\n", (t.total_ms - phases_ms) / f);
                std::fflush(stdout);
            }
        }
    }
    std::printf("\nbest round medians, ms; speed-up: frame(1 thread on that CPU) / frame(2 threads); "
                "efficiency: 1 / (1/frame(1 thread) on the two fastest CPUs, summed) / frame(2 threads)\n");
    for (const auto& [name, per] : medians) {
        std::vector<double> best(per.size());
        for (size_t i = 0; i < per.size(); ++i) best[i] = *std::min_element(per[i].begin(), per[i].end());
        const double two = best.back();
        std::vector<double> alone(best.begin(), best.end() - 1);
        std::sort(alone.begin(), alone.end());
        const double rate = 1 / alone[0] + (alone.size() > 1 ? 1 / alone[1] : 0);
        std::printf("%-7s", name.c_str());
        for (size_t i = 0; i + 1 < per.size(); ++i)
            std::printf("  %s %.2f (speed-up %.2f)", configs[i].name.c_str(), best[i], best[i] / two);
        std::printf("  2 threads %.2f  efficiency %.2f\n", two, 1 / rate / two);
    }
    return 0;
}
