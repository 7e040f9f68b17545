// time_vs_error: for docs/peer-scene.md's phong and marble frames, frame time against error vs the
// double-precision reference, for smash's accurate and fast tiers (at the given thread counts)
// and each peer whose program was built beside it: llvmpipe (peer_llvmpipe), SwiftShader and
// lavapipe (peer_vulkan), each run as a child process. Writes DIR/time_vs_error.csv and prints the
// table; plot_time_vs_error.py draws the charts from the CSV.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <smash/jit/cache.hpp>

#include "cli.hpp"
#include "child_process.hpp"
#include "image.hpp"
#include "peer_scene.hpp"
#include "reference.hpp"
#include "smash_peer.hpp"

using namespace smash::peer;

namespace {

constexpr Shading shadings[] = {Shading::phong, Shading::marble};

struct Options {
    int frames = 10, warmup = 2, reference_threads = 0, rounds = 1;
    std::vector<int> threads{1, 2};
    std::string out = "out/time_vs_error";
    std::vector<std::string> peers{"llvmpipe", "swiftshader", "lavapipe"};
};

[[noreturn]] void usage() {
    std::fprintf(stderr,
                 "usage: time_vs_error [--out DIR] [--frames N] [--warmup N] [--threads 1,2]\n"
                 "                     [--reference-threads N] [--no-llvmpipe] [--no-vulkan] [--rounds N]\n"
                 "  --out     output directory for time_vs_error.csv (plot_time_vs_error.py draws its charts)\n"
                 "            (default out/time_vs_error)\n"
                 "  --frames  timed frames per point, the median is reported (at least 10; default 10)\n"
                 "  --rounds  smash and the peers alternate N times; a point's time is its best round median\n"
                 "  --no-llvmpipe, --no-vulkan  leave out llvmpipe, or SwiftShader and lavapipe\n");
    std::exit(2);
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage();
            return argv[++i];
        };
        if (a == "--frames")
            o.frames = std::max(10, std::stoi(value()));
        else if (a == "--warmup")
            o.warmup = std::max(0, std::stoi(value()));
        else if (a == "--rounds")
            o.rounds = std::max(1, std::stoi(value()));
        else if (a == "--reference-threads")
            o.reference_threads = std::stoi(value());
        else if (a == "--out")
            o.out = value();
        else if (a == "--no-llvmpipe")
            std::erase(o.peers, "llvmpipe");
        else if (a == "--no-vulkan") {
            std::erase(o.peers, "swiftshader");
            std::erase(o.peers, "lavapipe");
        }
        else if (a == "--threads") {
            o.threads = parse_int_list(value());
            for (int& t : o.threads) t = std::max(1, t);
            if (o.threads.empty()) usage();
        } else
            usage();
    }
    return o;
}

// mkdir -p.
void make_dirs(const std::string& path) {
    for (size_t p = 1; p <= path.size(); ++p)
        if (p == path.size() || path[p] == '/') {
            const std::string prefix = path.substr(0, p);
            if (mkdir(prefix.c_str(), 0755) != 0 && errno != EEXIST)
                throw std::runtime_error("cannot create directory " + prefix);
        }
}

struct Point {
    std::string scene, renderer, tier;  // tier: accurate / fast for smash, "-" for a peer
    int threads = 1;
    double ms = 0;
    ImageDiff d;
};

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv);
        // Compiles measured from scratch, never from the disk cache (bench/startup measures that).
        smash::jit::set_cache_options({false, "", 0});
        make_dirs(o.out);
        const PeerScene scene = make_peer_scene();
        std::printf("peer scene (docs/peer-scene.md): %dx%d, %d vertices, %d triangles; %d warm-up + %d timed frames "
                    "per point\n",
                    scene.width, scene.height, scene.vertex_count(), scene.triangle_count(), o.warmup, o.frames);

        auto t0 = std::chrono::steady_clock::now();
        const ReferenceRenderer reference(scene, o.reference_threads);
        Image ref[2];
        for (int s = 0; s < 2; ++s) reference.render(shadings[s], ref[s]);
        std::printf("reference (double precision): %.1f s\n",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        std::fflush(stdout);

        std::vector<Point> points;
        SmashRenderer smash(scene);
        std::vector<PeerProgram> peers;  // those asked for and built
        for (const PeerProgram& p : peer_programs()) {
            if (std::find(o.peers.begin(), o.peers.end(), p.name) == o.peers.end())
                std::printf("%s: left out, no %s points\n", p.name.c_str(), p.name.c_str());
            else if (access(p.path.c_str(), X_OK) != 0)
                std::printf("%s not found (OSMesa or Vulkan missing at build time?): no %s points\n", p.path.c_str(),
                            p.name.c_str());
            else
                peers.push_back(p);
        }
        std::string threads_list;
        for (int t : o.threads) threads_list += (threads_list.empty() ? "" : ",") + std::to_string(t);
        // Per peer, per (scene, threads): its best round median.
        std::map<std::string, std::map<std::pair<std::string, int>, double>> peer_best;
        std::map<std::string, bool> skipped;  // the peer's driver is not installed
        int peer_code = 0;
        for (int round = 0; round < o.rounds; ++round) {
            if (o.rounds > 1) std::printf("round %d of %d\n", round + 1, o.rounds);
            size_t n = 0;
            for (int s = 0; s < 2; ++s)
                for (bool fast : {false, true})
                    for (int threads : o.threads) {
                        Image img;
                        const SmashTiming t = smash.render(shadings[s], threads, fast, img, o.frames, o.warmup);
                        Point p{shading_name(shadings[s]), "smash", fast ? "fast" : "accurate", threads, t.median_ms,
                                compare(img, ref[s])};
                        std::printf("  smash %-6s %-8s %dt: %8.2f ms  RMSE %.3e\n", p.scene.c_str(), p.tier.c_str(),
                                    threads, p.ms, p.d.rmse);
                        std::fflush(stdout);
                        if (round == 0) points.push_back(p);
                        points[n].ms = std::min(points[n].ms, p.ms);
                        ++n;
                    }
            // ---- the peers, each in its own process (each renders its own copy of the reference too).
            for (const PeerProgram& peer : peers) {
                if (skipped[peer.name]) continue;
                const std::string dir = o.out + "/" + peer.name;
                make_dirs(dir);
                std::string args;
                for (const std::string& a : peer.args) args += " " + a;
                std::printf("running %s%s --dump %s --frames %d --threads %s\n", peer.path.c_str(), args.c_str(),
                            dir.c_str(), o.frames, threads_list.c_str());
                std::fflush(stdout);
                std::map<std::pair<std::string, int>, double> peer_ms;
                int code = 0;
                if (!run_peer(peer, dir, o.frames, threads_list, peer_ms, code, false)) {
                    std::printf("could not run %s\n", peer.path.c_str());
                    peer_code = -1;
                    continue;
                }
                if (code == peer_skipped) {
                    std::printf("%s: skipped (its driver is not installed)\n", peer.name.c_str());
                    skipped[peer.name] = true;
                    continue;
                }
                if (code != 0) {
                    std::printf("%s exit code %d (its points are kept)\n", peer.name.c_str(), code);
                    peer_code = code;
                }
                for (const auto& [key, ms] : peer_ms) {
                    auto& best = peer_best[peer.name];
                    const auto it = best.find(key);
                    best[key] = it == best.end() ? ms : std::min(it->second, ms);
                }
            }
        }
        for (const PeerProgram& peer : peers)
            for (int s = 0; s < 2; ++s)
                for (int threads : o.threads) {
                    if (skipped[peer.name]) continue;
                    const std::string name = shading_name(shadings[s]), who = peer.name;
                    const std::string path =
                        o.out + "/" + who + "/" + who + "_" + name + "_" + std::to_string(threads) + "t.pfm";
                    const auto& best = peer_best[who];
                    const auto it = best.find({name, threads});
                    if (it == best.end() || access(path.c_str(), R_OK) != 0) {
                        std::printf("  %s %s %dt: no timing or no image\n", who.c_str(), name.c_str(), threads);
                        continue;
                    }
                    // A PFM has no alpha (read back as 1 everywhere): the diff is over the reference's
                    // covered pixels.
                    Point p{name, who, "-", threads, it->second, compare(read_pfm(path), ref[s])};
                    std::printf("  %s %-6s %dt: %8.2f ms  RMSE %.3e\n", who.c_str(), name.c_str(), threads, p.ms,
                                p.d.rmse);
                    points.push_back(p);
                }

        // ---- CSV, table, charts.
        const std::string csv_path = o.out + "/time_vs_error.csv";
        FILE* csv = std::fopen(csv_path.c_str(), "w");
        if (!csv) throw std::runtime_error("cannot write " + csv_path);
        std::fprintf(csv, "scene,renderer,tier,threads,ms,rmse,max_abs,psnr\n");
        std::printf("\n%-7s %-11s %-9s %7s %9s %10s %10s %8s\n", "scene", "renderer", "tier", "threads", "ms", "rmse",
                    "max_abs", "psnr");
        for (const Point& p : points) {
            std::fprintf(csv, "%s,%s,%s,%d,%.3f,%.4e,%.4e,%.2f\n", p.scene.c_str(), p.renderer.c_str(),
                         p.tier.c_str(), p.threads, p.ms, p.d.rmse, p.d.max_abs, p.d.psnr_db);
            std::printf("%-7s %-11s %-9s %7d %9.2f %10.3e %10.3e %8.2f\n", p.scene.c_str(), p.renderer.c_str(),
                        p.tier.c_str(), p.threads, p.ms, p.d.rmse, p.d.max_abs, p.d.psnr_db);
        }
        std::fclose(csv);
        std::printf("ms: median of %d frames, the best of %d round%s (a peer: its program's notrim rows); rmse, "
                    "max_abs over RGB of pixels covered by both, vs the double-precision reference; psnr = 20 "
                    "log10(reference peak / rmse) dB\n",
                    o.frames, o.rounds, o.rounds > 1 ? "s" : "");
        std::printf("wrote %s\n", csv_path.c_str());
        std::printf("charts: python3 bench/peer/plot_time_vs_error.py %s (Debian: python3-matplotlib)\n",
                    csv_path.c_str());
        return peer_code == 0 ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "time_vs_error: %s\n", e.what());
        return 1;
    }
}
