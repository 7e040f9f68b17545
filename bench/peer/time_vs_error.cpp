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

#include "child_process.hpp"
#include "image.hpp"
#include "peer_cli.hpp"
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
    std::vector<int> samples{1};  // smash's samples per pixel (MSAA)
    int ideal = 0;                // > 0: RMSE also against the n x n supersampled ideal image
    bool fast = true;             // smash's fast tier too
    bool stats = false;           // print smash's counters of each point's last frame
    std::string dump;             // non-empty: smash's image of each point (round 1) as a PFM there
};

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("Time against error: smash (each tier, thread count and sample count) and the peers on the peer "
                 "scene, as a CSV that plot_time_vs_error.py draws.",
                 "time_vs_error");
    add_frames(app, o.frames, 10, o.warmup, 0);
    add_threads(app, o.threads);
    add_reference_threads(app, o.reference_threads);
    add_peer_choice(app, o.peers);
    app.add_option("--out", o.out, "output directory for time_vs_error.csv (default out/time_vs_error)")
        ->type_name("DIR");
    app.add_option("--rounds", o.rounds,
                   "smash and the peers alternate N times; a point's time is its best round "
                   "median (default 1)")
        ->check(CLI::Range(1, 1000));
    app.add_option("--samples", o.samples,
                   "smash's samples per pixel, each a point (1, 4, 8: MSAA; default 1); with "
                   "4, llvmpipe at 4x too (a multisampled FBO; the only count it offers here)")
        ->delimiter(',')
        ->check(CLI::IsMember({1, 4, 8}))
        ->type_name("1,4,8");
    app.add_option("--ideal", o.ideal,
                   "also the RMSE against the ideal image, the reference at N x N samples per "
                   "pixel (N >= 8), over the frame, the silhouette and the interior")
        ->check(CLI::Range(8, 64));
    app.add_flag("!--no-fast", o.fast, "smash's accurate tier only");
    app.add_flag("--stats", o.stats, "print smash's counters of each point's last frame");
    app.add_option("--dump-smash", o.dump,
                   "write smash's image of each point (round 1) as "
                   "DIR/smash_SCENE_TIER_Sx_Tt.pfm (to compare frames across builds)")
        ->type_name("DIR");
    parse_or_exit(app, argc, argv);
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
    int samples = 1;
    IdealErrors ideal;  // zeros without --ideal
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
        Image ideal[2];
        if (o.ideal) {
            t0 = std::chrono::steady_clock::now();
            for (int s = 0; s < 2; ++s) ideal[s] = reference.render_ideal(shadings[s], o.ideal);
            const IdealErrors self = compare_to_ideal(ref[0], ideal[0]);
            std::printf(
                "ideal reference (%dx%d samples per pixel): %.1f s; phong: %lld silhouette, %lld interior pixels; "
                "the 1-sample reference against it: RMSE frame %.3e, silhouette %.3e, interior %.3e\n",
                o.ideal, o.ideal, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                (long long)self.silhouette_pixels, (long long)self.interior_pixels, self.frame, self.silhouette,
                self.interior);
            std::fflush(stdout);
        }
        const auto to_ideal = [&](const Image& img, int s) {
            return o.ideal ? compare_to_ideal(img, ideal[s]) : IdealErrors{};
        };

        std::vector<Point> points;
        SmashRenderer smash(scene);
        std::vector<PeerProgram> peers;  // those asked for and built
        for (const PeerProgram& p : peer_programs()) {
            if (std::find(o.peers.begin(), o.peers.end(), p.name) == o.peers.end())
                std::printf("%s: left out, no %s points\n", p.name.c_str(), p.name.c_str());
            else if (access(p.path.c_str(), X_OK) != 0)
                std::printf("%s not found (OSMesa or Vulkan missing at build time?): no %s points\n", p.path.c_str(),
                            p.name.c_str());
            else peers.push_back(p);
        }
        std::string threads_list;
        for (int t : o.threads) threads_list += (threads_list.empty() ? "" : ",") + std::to_string(t);
        // Per (peer, samples), per (scene, threads): its best round median. llvmpipe multisamples at
        // 4x where smash does (it offers no 8x here); the Vulkan peers draw 1 sample.
        std::map<std::pair<std::string, int>, std::map<std::pair<std::string, int>, double>> peer_best;
        const bool lp4 = std::find(o.samples.begin(), o.samples.end(), 4) != o.samples.end();
        auto peer_samples = [&](const PeerProgram& p) {
            return p.name == "llvmpipe" && lp4 ? std::vector<int>{1, 4} : std::vector<int>{1};
        };
        std::map<std::string, bool> skipped;  // the peer's driver is not installed
        int peer_code = 0;
        for (int round = 0; round < o.rounds; ++round) {
            if (o.rounds > 1) std::printf("round %d of %d\n", round + 1, o.rounds);
            size_t n = 0;
            for (int s = 0; s < 2; ++s)
                for (bool fast : {false, true})
                    for (int samples : o.samples)
                        for (int threads : o.threads) {
                            if (fast && !o.fast) continue;
                            Image img;
                            smash.set_samples(samples);
                            const SmashTiming t = smash.render(shadings[s], threads, fast, img, o.frames, o.warmup);
                            Point p{shading_name(shadings[s]),
                                    "smash",
                                    fast ? "fast" : "accurate",
                                    threads,
                                    t.median_ms,
                                    compare(img, ref[s]),
                                    samples,
                                    to_ideal(img, s)};
                            std::printf(
                                "  smash %-6s %-8s %dx %dt: %8.2f ms (cpu %8.2f ms)  RMSE %.3e  vs ideal: frame %.3e "
                                "silhouette %.3e interior %.3e\n",
                                p.scene.c_str(), p.tier.c_str(), samples, threads, p.ms, t.median_cpu_ms, p.d.rmse,
                                p.ideal.frame, p.ideal.silhouette, p.ideal.interior);
                            if (o.stats) std::printf("%s", t.stats.c_str());
                            if (!o.dump.empty() && round == 0) {
                                make_dirs(o.dump);
                                write_pfm(img, o.dump + "/smash_" + p.scene + "_" + p.tier + "_" +
                                                   std::to_string(samples) + "x_" + std::to_string(threads) + "t.pfm");
                            }
                            std::fflush(stdout);
                            if (round == 0) points.push_back(p);
                            points[n].ms = std::min(points[n].ms, p.ms);
                            ++n;
                        }
            // ---- the peers, each in its own process (each renders its own copy of the reference too).
            for (const PeerProgram& peer : peers)
                for (int samples : peer_samples(peer)) {
                    if (skipped[peer.name]) continue;
                    const std::string dir = o.out + "/" + peer.name;
                    make_dirs(dir);
                    std::string args;
                    for (const std::string& a : peer.args) args += " " + a;
                    if (samples != 1) args += " --samples " + std::to_string(samples);
                    std::printf("running %s%s --dump %s --frames %d --threads %s\n", peer.path.c_str(), args.c_str(),
                                dir.c_str(), o.frames, threads_list.c_str());
                    std::fflush(stdout);
                    std::map<std::pair<std::string, int>, double> peer_ms;
                    int code = 0;
                    if (!run_peer(peer, dir, o.frames, threads_list, peer_ms, code, false, samples)) {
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
                        auto& best = peer_best[{peer.name, samples}];
                        const auto it = best.find(key);
                        best[key] = it == best.end() ? ms : std::min(it->second, ms);
                    }
                }
        }
        for (const PeerProgram& peer : peers)
            for (int samples : peer_samples(peer))
                for (int s = 0; s < 2; ++s)
                    for (int threads : o.threads) {
                        if (skipped[peer.name]) continue;
                        const std::string name = shading_name(shadings[s]), who = peer.name;
                        const std::string path = o.out + "/" + who + "/" + who + "_" + name + "_" +
                                                 std::to_string(threads) + "t" +
                                                 (samples > 1 ? "_" + std::to_string(samples) + "x" : "") + ".pfm";
                        const auto& best = peer_best[{who, samples}];
                        const auto it = best.find({name, threads});
                        if (it == best.end() || access(path.c_str(), R_OK) != 0) {
                            std::printf("  %s %s %dx %dt: no timing or no image\n", who.c_str(), name.c_str(), samples,
                                        threads);
                            continue;
                        }
                        // A PFM has no alpha (read back as 1 everywhere): the diff is over the reference's
                        // covered pixels (the ideal comparison takes the background as drawn, 0).
                        const Image img = read_pfm(path);
                        Point p{name, who, "-", threads, it->second, compare(img, ref[s]), samples, to_ideal(img, s)};
                        std::printf("  %s %-6s %dx %dt: %8.2f ms  RMSE %.3e  vs ideal: frame %.3e silhouette %.3e "
                                    "interior %.3e\n",
                                    who.c_str(), name.c_str(), samples, threads, p.ms, p.d.rmse, p.ideal.frame,
                                    p.ideal.silhouette, p.ideal.interior);
                        points.push_back(p);
                    }

        // ---- CSV, table, charts.
        const std::string csv_path = o.out + "/time_vs_error.csv";
        FILE* csv = std::fopen(csv_path.c_str(), "w");
        if (!csv) throw std::runtime_error("cannot write " + csv_path);
        std::fprintf(csv, "scene,renderer,tier,threads,ms,rmse,max_abs,psnr,samples,ideal_rmse_frame,"
                          "ideal_rmse_silhouette,ideal_rmse_interior\n");
        std::printf("\n%-7s %-11s %-9s %7s %7s %9s %10s %10s %8s %11s %11s %11s\n", "scene", "renderer", "tier",
                    "samples", "threads", "ms", "rmse", "max_abs", "psnr", "ideal_frame", "ideal_sil", "ideal_int");
        for (const Point& p : points) {
            std::fprintf(csv, "%s,%s,%s,%d,%.3f,%.4e,%.4e,%.2f,%d,%.4e,%.4e,%.4e\n", p.scene.c_str(),
                         p.renderer.c_str(), p.tier.c_str(), p.threads, p.ms, p.d.rmse, p.d.max_abs, p.d.psnr_db,
                         p.samples, p.ideal.frame, p.ideal.silhouette, p.ideal.interior);
            std::printf("%-7s %-11s %-9s %7d %7d %9.2f %10.3e %10.3e %8.2f %11.3e %11.3e %11.3e\n", p.scene.c_str(),
                        p.renderer.c_str(), p.tier.c_str(), p.samples, p.threads, p.ms, p.d.rmse, p.d.max_abs,
                        p.d.psnr_db, p.ideal.frame, p.ideal.silhouette, p.ideal.interior);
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
