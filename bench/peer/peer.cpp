// peer: renders docs/peer-scene.md's phong and marble frames with smash at 1 and 2 threads, in both
// precision tiers, and prints ms per frame, first-frame time, shaded fragments per second, the
// pipeline's counts and the difference from the double-precision reference. Then runs each peer
// program built beside it (peer_llvmpipe; peer_vulkan for SwiftShader and lavapipe), each a separate
// process (llvmpipe and lavapipe bring their own LLVM), reads its dumped images and prints smash vs
// that peer: image difference and speed ratio. With --rounds N smash and the peers alternate N
// times (these machines' speed swings for seconds to minutes): each configuration's best round
// median and the range of the rounds' ratios.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
    int frames = 20, warmup = 3, reference_threads = 0, rounds = 1;
    std::vector<int> threads{1, 2};
    std::string dump;
    std::vector<std::string> peers{"llvmpipe", "swiftshader", "lavapipe"};
    bool stats = false;                 // print smash's counters of each row's last frame
    std::string only_scene, only_tier;  // empty: all
};

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("smash against the peers (llvmpipe; SwiftShader and lavapipe through Vulkan) on the peer scene "
                 "(docs/peer-scene.md): frame times, images against the double-precision reference, work counts.",
                 "peer");
    add_frames(app, o.frames, 1, o.warmup, 0);
    add_threads(app, o.threads);
    add_reference_threads(app, o.reference_threads);
    add_peer_choice(app, o.peers);
    app.add_option("--dump", o.dump, "write every image as a PFM file into DIR")->type_name("DIR");
    app.add_option("--rounds", o.rounds, "smash and the peers alternate N times (default 1)")
        ->check(CLI::Range(1, 1000));
    app.add_flag("--stats", o.stats, "print smash's counters of each row's last frame");
    app.add_option("--scene", o.only_scene, "one scene only")->check(CLI::IsMember({"phong", "marble"}));
    app.add_option("--tier", o.only_tier, "one smash tier only")->check(CLI::IsMember({"accurate", "fast"}));
    parse_or_exit(app, argc, argv);
    return o;
}

const char* check(int64_t got, int64_t expected) { return got == expected ? "ok" : "DIFFERS"; }

struct SmashRow {
    Shading shading;
    int threads;
    bool fast;
    SmashTiming t;
    ImageDiff d;
    int64_t covered;
    Image img;
    std::vector<double> round_ms;  // the median of each round
};

double smallest(const std::vector<double>& v) { return v.empty() ? 0 : *std::min_element(v.begin(), v.end()); }

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv);
        // Compiles measured from scratch, never from the disk cache (bench/startup measures that).
        smash::jit::set_cache_options({false, "", 0});
        const PeerScene scene = make_peer_scene();
        std::printf("peer scene (docs/peer-scene.md): %dx%d, %d vertices, %d triangles\n", scene.width, scene.height,
                    scene.vertex_count(), scene.triangle_count());
        if (!o.dump.empty()) mkdir(o.dump.c_str(), 0755);

        auto t0 = std::chrono::steady_clock::now();
        const ReferenceRenderer reference(scene, o.reference_threads);
        Image ref[2];
        for (int s = 0; s < 2; ++s) reference.render(shadings[s], ref[s]);
        const ReferenceCounts& rc = reference.counts();
        std::printf("reference: %.1f s; covered pixels %lld (%s), depth-test passes %lld (%s)\n",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                    (long long)rc.covered_pixels, check(rc.covered_pixels, PeerScene::expected_covered_pixels),
                    (long long)rc.depth_passes, check(rc.depth_passes, PeerScene::expected_depth_passes));

        SmashRenderer smash(scene);
        const std::string mip = smash.check_mip_chains();
        std::printf("smash MIP chains vs the scene's (kd, ks, 9 levels, RGB bytes): %s\n",
                    mip.empty() ? "identical" : ("DIFFER: " + mip).c_str());

        // smash rasterizes each tile's front faces before its back faces (ContextOptions::front_first),
        // so fewer fragments pass its early test than in submission order: in submission order the
        // count must be the scene's, and the image the same bits.
        bool all_ok = mip.empty();
        for (int s = 0; s < 2; ++s) {
            if (!o.only_scene.empty() && o.only_scene != shading_name(shadings[s])) continue;
            Image img[2];
            SmashTiming t[2];
            for (int v = 0; v < 2; ++v) {
                smash.set_front_first(v == 1);
                t[v] = smash.render(shadings[s], 1, false, img[v], 1, 0);
            }
            const int64_t passed = t[0].fragments_covered - t[0].fragments_early_z_rejected;
            const bool same =
                img[0].rgba.size() == img[1].rgba.size() &&
                std::memcmp(img[0].rgba.data(), img[1].rgba.data(), img[0].rgba.size() * sizeof(float)) == 0;
            std::printf(
                "smash %s in submission order: early-z ok %lld (%s); front faces first: %lld, the same image: %s\n",
                shading_name(shadings[s]), (long long)passed, check(passed, PeerScene::expected_depth_passes),
                (long long)(t[1].fragments_covered - t[1].fragments_early_z_rejected), same ? "yes" : "NO");
            all_ok = all_ok && same && passed == PeerScene::expected_depth_passes;
        }
        std::vector<SmashRow> rows;
        std::printf("\nsmash: %d warm-up + %d timed frames per row (clear + draw_elements(300000) + finish)\n",
                    o.warmup, o.frames);
        std::printf("%-7s %-8s %7s %9s %8s %10s %9s %9s %-7s %10s %-7s %9s %8s %9s %9s %8s\n", "scene", "tier",
                    "threads", "ms/frame", "min ms", "first ms", "Mfrag/s", "covered", "", "early-z ok", "", "shaded",
                    "PSNR dB", "RMSE", "max abs", "cov diff");
        std::vector<PeerProgram> peers;  // those asked for and built
        for (const PeerProgram& p : peer_programs())
            if (std::find(o.peers.begin(), o.peers.end(), p.name) != o.peers.end()) {
                if (access(p.path.c_str(), X_OK) == 0) peers.push_back(p);
                else
                    std::printf("%s: %s not built, no %s comparison\n", p.name.c_str(), p.path.c_str(), p.name.c_str());
            }
        std::string dir = o.dump;
        if (!peers.empty() && dir.empty()) {
            char tmpl[] = "/tmp/peer_dump_XXXXXX";
            if (!mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
            dir = tmpl;
        }
        std::string threads_list;
        for (int t : o.threads) threads_list += (threads_list.empty() ? "" : ",") + std::to_string(t);
        // Per peer, per (scene, threads): its median in each round.
        std::map<std::string, std::map<std::pair<std::string, int>, std::vector<double>>> peer_rounds;
        std::map<std::string, bool> skipped;  // the peer's driver is not installed
        int code = 0;
        for (int round = 0; round < o.rounds; ++round) {
            if (o.rounds > 1) std::printf("\n==== round %d of %d\n", round + 1, o.rounds);
            size_t row = 0;
            for (bool fast : {false, true})
                for (int s = 0; s < 2; ++s)
                    for (int threads : o.threads) {
                        if ((!o.only_scene.empty() && o.only_scene != shading_name(shadings[s])) ||
                            (!o.only_tier.empty() && o.only_tier != (fast ? "fast" : "accurate")))
                            continue;
                        Image img;
                        SmashRow r{shadings[s], threads, fast, {}, {}, 0, {}, {}};
                        r.t = smash.render(shadings[s], threads, fast, img, o.frames, o.warmup);
                        r.d = compare(img, ref[s]);
                        r.covered = img.covered_count();
                        const int64_t passed = r.t.fragments_covered - r.t.fragments_early_z_rejected;
                        std::printf(
                            "%-7s %-8s %7d %9.2f %8.2f %10.1f %9.1f %9lld %-7s %10lld %-7s %9lld %8.1f %9.2e %9.2e "
                            "%8lld\n",
                            shading_name(shadings[s]), fast ? "fast" : "accurate", threads, r.t.median_ms, r.t.min_ms,
                            r.t.first_frame_ms, double(passed) / r.t.median_ms * 1e-3, (long long)r.covered,
                            check(r.covered, PeerScene::expected_covered_pixels), (long long)passed, "(front)",
                            (long long)r.t.fragments_shaded, r.d.psnr_db, r.d.rmse, r.d.max_abs,
                            (long long)(r.d.only_in_test + r.d.only_in_reference));
                        std::fflush(stdout);
                        all_ok = all_ok && r.covered == PeerScene::expected_covered_pixels;
                        if (r.t.fragments_shaded + r.t.fragments_overdrawn != passed ||
                            r.t.lanes_shaded != r.t.fragments_shaded)
                            std::printf(
                                "        note: fragments shaded %lld + overdrawn %lld != covered - early-z rejected "
                                "%lld, or kernel lanes %lld != fragments shaded\n",
                                (long long)r.t.fragments_shaded, (long long)r.t.fragments_overdrawn, (long long)passed,
                                (long long)r.t.lanes_shaded);
                        if (o.stats) std::printf("%s", r.t.stats.c_str());
                        if (!o.dump.empty())
                            write_pfm(img, o.dump + "/smash_" + shading_name(shadings[s]) + "_" +
                                               (fast ? "fast_" : "") + std::to_string(threads) + "t.pfm");
                        r.img = std::move(img);
                        if (round == 0) {
                            r.round_ms.push_back(r.t.median_ms);
                            rows.push_back(std::move(r));
                        } else {  // the first round's row stays (frames are bit-identical round to round)
                            rows[row].round_ms.push_back(r.t.median_ms);
                        }
                        ++row;
                    }
            for (const PeerProgram& p : peers) {
                if (skipped[p.name]) continue;
                std::map<std::pair<std::string, int>, double> peer_ms;
                std::string args;
                for (const std::string& a : p.args) args += " " + a;
                std::printf("\n---- %s%s --dump %s --frames %d --threads %s\n", p.path.c_str(), args.c_str(),
                            dir.c_str(), o.frames, threads_list.c_str());
                int peer_code = 0;
                if (!run_peer(p, dir, o.frames, threads_list, peer_ms, peer_code)) {
                    std::printf("could not run %s\n", p.path.c_str());
                    return 1;
                }
                std::printf("---- %s exit code %d%s\n", p.name.c_str(), peer_code,
                            peer_code == peer_skipped ? " (skipped: no driver)" : "");
                if (peer_code == peer_skipped) skipped[p.name] = true;
                else if (peer_code != 0) code = peer_code;
                for (const auto& [key, ms] : peer_ms) peer_rounds[p.name][key].push_back(ms);
            }
        }
        std::printf(
            "ms/frame: median of the timed frames; first ms: shader capture + context + compile + first frame; "
            "Mfrag/s: early-z ok (llvmpipe's samples passed) / median; covered: alpha > 0 pixels (PEER_SCENE 355936); "
            "early-z ok: "
            "fragments covered - early-z rejected (PEER_SCENE 533904); shaded: fragments the kernel shaded (early-z ok "
            "minus those a later "
            "fragment of the tile covered again); PSNR "
            "(peak = reference max), RMSE, max abs over pixels both cover, vs the double reference\n");
        if (!o.dump.empty())
            for (int s = 0; s < 2; ++s) write_pfm(ref[s], o.dump + "/reference_" + shading_name(shadings[s]) + ".pfm");

        if (peers.empty()) {
            std::printf("\nno peer comparison\n");
            return all_ok ? 0 : 1;
        }
        for (const PeerProgram& p : peers) {
            if (skipped[p.name]) {
                std::printf("\nsmash vs %s: skipped (its driver is not installed)\n", p.name.c_str());
                continue;
            }
            const auto& medians = peer_rounds[p.name];
            std::printf("\nsmash vs %s (%s: its notrim rows; ms: the best of %d round median%s; image diff "
                        "over smash's covered pixels, peak = smash's max)\n",
                        p.name.c_str(), p.name.c_str(), o.rounds,
                        o.rounds > 1 ? "s, ratios: that of the best medians, the range of the rounds' and their median "
                                       "(each round's ratio is of medians measured a few seconds apart: the figure "
                                       "to read on a machine whose speed drifts)"
                                     : "");
            std::printf("%-7s %-8s %7s %10s %14s %10s %13s %8s %9s %9s\n", "scene", "tier", "threads", "smash ms",
                        (p.name.substr(0, 11) + " ms").c_str(), "peer/smash", "round ratios", "median", "PSNR dB",
                        "max abs");
            for (const SmashRow& r : rows) {
                const std::string name = shading_name(r.shading);
                const auto it = medians.find({name, r.threads});
                const double pms = it == medians.end() ? 0 : smallest(it->second);
                std::vector<double> ratios;  // each round's
                if (it != medians.end())
                    for (size_t k = 0; k < std::min(it->second.size(), r.round_ms.size()); ++k)
                        ratios.push_back(it->second[k] / r.round_ms[k]);
                std::sort(ratios.begin(), ratios.end());
                const double lo = ratios.empty() ? 0 : ratios.front(), hi = ratios.empty() ? 0 : ratios.back();
                const size_t m = ratios.size() / 2;
                const double median = ratios.empty()      ? 0
                                      : ratios.size() % 2 ? ratios[m]
                                                          : (ratios[m - 1] + ratios[m]) / 2;
                const std::string path = dir + "/" + p.name + "_" + name + "_" + std::to_string(r.threads) + "t.pfm";
                const bool have_img = access(path.c_str(), R_OK) == 0;
                ImageDiff d;
                if (have_img) d = compare(read_pfm(path), r.img);  // a PFM has no alpha: 1 everywhere
                const double sms = smallest(r.round_ms);
                std::printf("%-7s %-8s %7d %10.2f", name.c_str(), r.fast ? "fast" : "accurate", r.threads, sms);
                if (pms > 0) std::printf(" %14.2f %10.2f %6.2f-%-6.2f %8.2f", pms, pms / sms, lo, hi, median);
                else std::printf(" %14s %10s %13s %8s", "-", "-", "-", "-");
                if (have_img) std::printf(" %9.1f %9.2e\n", d.psnr_db, d.max_abs);
                else std::printf("  (no %s image)\n", p.name.c_str());
            }
        }
        return all_ok && code == 0 ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "peer: %s\n", e.what());
        return 1;
    }
}
