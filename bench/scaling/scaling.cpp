// scaling: how a frame's cost grows with work. The PEER_SCENE phong sphere (docs/peer-scene.md) at
// 10k, 100k, 1M and 10M triangles (1920x1080) and at 1280x720, 1920x1080, 3840x2160 and 7680x4320
// (100k triangles), plus 10M triangles at 7680x4320, drawn by smash (bench/peer's SmashRenderer, in
// this process) and by llvmpipe (scaling_llvmpipe, a process per point: it brings its own LLVM and
// reads LP_NUM_THREADS once), one after the other for every point and thread count in every round.
// Prints a table and writes a CSV for plot_scaling.py; asserts no speed. A point whose estimated
// memory exceeds what the machine has available is skipped with the reason.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "child_process.hpp"
#include "peer_cli.hpp"
#include "smash_peer.hpp"

using namespace smash;

namespace {

struct Point {
    int width, height, stacks, slices;
    int64_t triangles() const { return 2 * int64_t(slices) * (stacks - 1); }
    int64_t vertices() const { return int64_t(stacks + 1) * (slices + 1); }
    int64_t pixels() const { return int64_t(width) * height; }
};

struct Options {
    int frames = 10, warmup = 2, rounds = 2;
    double budget_ms = 3000;  // a point's timed frames per renderer and thread count, about
    std::vector<int> threads{1, 2};
    std::vector<int64_t> triangles{10000, 100000, 1000000, 10000000};
    std::vector<std::string> sizes{"1280x720", "1920x1080", "3840x2160", "7680x4320"};
    bool corner = true, llvmpipe = true;
    std::string csv = "out/scaling/scaling.csv";
};

std::pair<int, int> parse_size(const std::string& v) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(v.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 16 || h < 16 || w > 16384 ||
        h > 16384 || w % 16)
        throw std::invalid_argument("'" + v + "' is not WxH with W a multiple of 16, both 16 to 16384");
    return {w, h};
}

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("The phong sphere at growing triangle counts and framebuffer sizes: smash and llvmpipe, ms per frame "
                 "against work (a CSV for plot_scaling.py).",
                 "scaling");
    peer::add_frames(app, o.frames, 1, o.warmup, 1);
    peer::add_threads(app, o.threads);
    app.add_option("--rounds", o.rounds, "rounds over every point (default 2); a time is its best round's median")
        ->check(CLI::Range(1, 100))
        ->type_name("N");
    app.add_option("--budget-ms", o.budget_ms,
                   "fewer frames (down to 3) where --frames of smash's would take longer than "
                   "this (default 3000)")
        ->check(CLI::Range(1.0, 1e7))
        ->type_name("MS");
    app.add_option("--triangles", o.triangles, "triangle counts at 1920x1080 (default 10000,100000,1000000,10000000)")
        ->delimiter(',')
        ->check(CLI::Range(int64_t(100), int64_t(100000000)))
        ->type_name("N,...");
    app.add_option("--sizes", o.sizes,
                   "framebuffer sizes at 100000 triangles (default 1280x720,1920x1080,3840x2160,"
                   "7680x4320)")
        ->delimiter(',')
        ->check(
            [](const std::string& v) {
                try {
                    parse_size(v);
                } catch (const std::invalid_argument& e) {
                    return std::string(e.what());
                }
                return std::string();
            },
            "WxH")
        ->type_name("WxH,...");
    app.add_flag_callback(
        "--no-corner", [&o] { o.corner = false; }, "leave out the largest triangle count at the largest size");
    app.add_flag_callback(
        "--no-llvmpipe", [&o] { o.llvmpipe = false; }, "smash alone");
    app.add_option("--csv", o.csv, "the CSV to write (default out/scaling/scaling.csv; its folder is made)")
        ->type_name("FILE");
    peer::parse_or_exit(app, argc, argv);
    return o;
}

// The sphere of about n triangles with the scene's stacks:slices ratio (201:250 at 100000).
Point tessellated(int width, int height, int64_t n) {
    const double k = std::sqrt(double(n) / 100000);
    return {width, height, std::max(2, int(std::lround(200 * k)) + 1), std::max(3, int(std::lround(250 * k)))};
}

std::vector<Point> points(const Options& o) {
    std::vector<Point> p;
    auto add = [&](Point q) {
        for (const Point& e : p)
            if (e.width == q.width && e.height == q.height && e.stacks == q.stacks && e.slices == q.slices) return;
        p.push_back(q);
    };
    for (int64_t n : o.triangles) add(tessellated(1920, 1080, n));
    for (const std::string& s : o.sizes) {
        const auto [w, h] = parse_size(s);
        add(tessellated(w, h, 100000));
    }
    if (o.corner && !o.triangles.empty() && !o.sizes.empty()) {
        std::pair<int, int> largest{0, 0};
        for (const std::string& s : o.sizes)
            if (const auto wh = parse_size(s); int64_t(wh.first) * wh.second > int64_t(largest.first) * largest.second)
                largest = wh;
        add(tessellated(largest.first, largest.second, *std::max_element(o.triangles.begin(), o.triangles.end())));
    }
    return p;
}

int64_t mem_available() {
    std::ifstream f("/proc/meminfo");
    for (std::string key; f >> key;) {
        int64_t kb = 0;
        f >> kb;
        if (key == "MemAvailable:") return kb * 1024;
        f.ignore(1 << 10, '\n');
    }
    return 0;
}

// Peak resident memory since the last reset, in MiB (VmHWM; writing 5 to clear_refs resets it).
void reset_peak() { std::ofstream("/proc/self/clear_refs") << "5"; }
double peak_mb() {
    std::ifstream f("/proc/self/status");
    for (std::string line; std::getline(f, line);)
        if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024;
    return 0;
}

// Memory a point needs at most, from the peak RSS measured on this machine (README "Memory"): bytes
// per vertex, per triangle and per pixel for smash (this process: the scene, its context and the
// frame read back) and for llvmpipe's process (its scene, GL's copy and llvmpipe's own).
int64_t estimate(const Point& p, bool llvmpipe) {
    const int64_t smash = p.vertices() * 200 + p.triangles() * 100 + p.pixels() * 48;
    const int64_t lp = p.vertices() * 300 + p.triangles() * 150 + p.pixels() * 60;
    return smash + (llvmpipe ? lp : 0) + (int64_t(256) << 20);
}

std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
    return buf;
}
std::string load_average() {
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
}

struct Result {
    double ms_median = 0, ms_min = 0, faults_per_frame = 0, peak_rss_mb = 0;
    int frames = 0;
    int64_t fragments = 0, lanes = 0;
    std::string stats;  // smash's counters (pipeline::to_string)
};

// The counters of smash's frame that explain where its time grows (README "Knees").
constexpr const char* counters[] = {"triangles_binned",     "bin_entries",   "tiles_visited",
                                    "triangles_hidden",     "blocks_tested", "fragments_early_z_rejected",
                                    "fragment_kernel_calls"};

int64_t counter(const std::string& stats, const std::string& name) {
    std::istringstream in(stats);
    std::string key;
    for (int64_t v = 0; in >> key >> v;)
        if (key == name) return v;
    return -1;
}

bool run_llvmpipe(const Options& o, const Point& p, int threads, int frames, Result& r, std::string& why) {
    const std::string exe = peer::self_dir() + "/scaling_llvmpipe";
    if (!std::filesystem::exists(exe)) return why = exe + " is not built (no OSMesa)", false;
    // The child's environment: llvmpipe's threads, its shader cache off, freed heap kept mapped
    // (bench/peer/README.md: glibc's trimming faults ~30 MB back in every frame here).
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    setenv("GLIBC_TUNABLES", "glibc.malloc.trim_threshold=4294967295", 1);
    std::string out;
    int rc = 0;
    const bool ran = peer::run_capture({exe, "--width", std::to_string(p.width), "--height", std::to_string(p.height),
                                        "--stacks", std::to_string(p.stacks), "--slices", std::to_string(p.slices),
                                        "--frames", std::to_string(frames), "--warmup", std::to_string(o.warmup)},
                                       out, rc, false);
    unsetenv("LP_NUM_THREADS");
    unsetenv("GLIBC_TUNABLES");
    unsetenv("MESA_SHADER_CACHE_DISABLE");
    if (!ran || rc != 0) return why = "scaling_llvmpipe failed (exit " + std::to_string(rc) + "): " + out, false;
    std::istringstream line(out.substr(out.rfind("llvmpipe ")));
    std::string tag;
    int lp_threads = 0;
    line >> tag >> r.ms_median >> r.ms_min >> r.frames >> r.fragments >> r.faults_per_frame >> r.peak_rss_mb >>
        lp_threads;
    if (!line || lp_threads != threads)
        return why = "scaling_llvmpipe gave '" + out + "' (LP_NUM_THREADS=" + std::to_string(threads) + ")", false;
    return true;
}

}  // namespace

int main(int argc, char** argv) try {
    const Options o = parse(argc, argv);
    const std::vector<Point> pts = points(o);
    std::filesystem::path csv_path(o.csv);
    if (csv_path.has_parent_path()) std::filesystem::create_directories(csv_path.parent_path());
    std::ofstream csv(o.csv);
    if (!csv) throw std::runtime_error("cannot write " + o.csv);
    csv << "width,height,pixels,stacks,slices,triangles,vertices,renderer,threads,round,ms_median,ms_min,frames,"
           "fragments,lanes,faults_per_frame,peak_rss_mb";
    for (const char* c : counters) csv << ',' << c;
    csv << '\n';
    std::printf(
        "scaling: %s; load average %s; %zu points, %d rounds, each point %d warm-up + median of up to %d frames, "
        "smash (accurate tier) then llvmpipe%s, threads",
        utc_now().c_str(), load_average().c_str(), pts.size(), o.rounds, o.warmup, o.frames,
        o.llvmpipe ? "" : " (off)");
    for (int t : o.threads) std::printf(" %d", t);
    std::printf("\n%-10s %9s %9s %-8s %3s %6s %10s %10s %11s %10s %9s %11s %9s\n", "size", "triangles", "vertices",
                "renderer", "thr", "frames", "ms median", "ms min", "fragments", "faults/fr", "peak MiB", "bin entries",
                "hidden");
    std::map<std::tuple<int, std::string, int>, Result> best;  // (point, renderer, threads)
    for (int round = 0; round < o.rounds; ++round) {
        std::printf("round %d (load average %s)\n", round + 1, load_average().c_str());
        for (size_t pi = 0; pi < pts.size(); ++pi) {
            const Point& p = pts[pi];
            const int64_t need = estimate(p, o.llvmpipe), have = mem_available();
            char size[32];
            std::snprintf(size, sizeof size, "%dx%d", p.width, p.height);
            if (need > have * 3 / 4) {
                std::printf("%-10s %9lld: skipped, it needs about %.1f GiB and %.1f GiB are available (3/4 of it "
                            "is the limit here, so that nothing swaps)\n",
                            size, (long long)p.triangles(), need / 1073741824.0, have / 1073741824.0);
                continue;
            }
            const peer::PeerScene scene = peer::make_peer_scene(p.width, p.height, p.stacks, p.slices);
            peer::SmashRenderer smash_renderer(scene);
            int frames = o.frames;
            {
                peer::Image probe;
                const double ms =
                    smash_renderer.render(peer::Shading::phong, o.threads.back(), false, probe, 1, 0).median_ms;
                frames = std::clamp(int(o.budget_ms / std::max(ms, 1e-3)), std::min(3, o.frames), o.frames);
            }
            for (int threads : o.threads) {
                std::vector<std::pair<std::string, Result>> results;
                {
                    peer::Image frame;
                    reset_peak();
                    const peer::SmashTiming t =
                        smash_renderer.render(peer::Shading::phong, threads, false, frame, frames, o.warmup);
                    Result r;
                    r.ms_median = t.median_ms, r.ms_min = t.min_ms, r.frames = t.frames;
                    r.fragments = t.fragments_shaded, r.lanes = t.lanes_shaded;
                    r.faults_per_frame = double(t.second_frame_faults), r.peak_rss_mb = peak_mb();
                    r.stats = t.stats;
                    results.emplace_back("smash", r);
                }
                if (o.llvmpipe) {
                    Result r;
                    std::string why;
                    if (run_llvmpipe(o, p, threads, frames, r, why)) results.emplace_back("llvmpipe", r);
                    else
                        std::printf("%-10s %9lld llvmpipe %dT: %s\n", size, (long long)p.triangles(), threads,
                                    why.c_str());
                }
                for (const auto& [name, r] : results) {
                    const bool s = !r.stats.empty();
                    std::printf("%-10s %9lld %9lld %-8s %3d %6d %10.3f %10.3f %11lld %10.0f %9.0f %11lld %9lld\n", size,
                                (long long)p.triangles(), (long long)p.vertices(), name.c_str(), threads, r.frames,
                                r.ms_median, r.ms_min, (long long)r.fragments, r.faults_per_frame, r.peak_rss_mb,
                                s ? (long long)counter(r.stats, "bin_entries") : -1LL,
                                s ? (long long)counter(r.stats, "triangles_hidden") : -1LL);
                    std::fflush(stdout);
                    csv << p.width << ',' << p.height << ',' << p.pixels() << ',' << p.stacks << ',' << p.slices << ','
                        << p.triangles() << ',' << p.vertices() << ',' << name << ',' << threads << ',' << round + 1
                        << ',' << r.ms_median << ',' << r.ms_min << ',' << r.frames << ',' << r.fragments << ','
                        << r.lanes << ',' << r.faults_per_frame << ',' << r.peak_rss_mb;
                    for (const char* c : counters) csv << ',' << (r.stats.empty() ? -1 : counter(r.stats, c));
                    csv << '\n';
                    Result& b = best[{int(pi), name, threads}];
                    if (b.frames == 0 || r.ms_median < b.ms_median) b = r;
                }
            }
        }
    }
    csv.close();
    std::printf("\nbest round per point (ms median); llvmpipe / smash\n%-10s %9s %3s %10s %10s %7s\n", "size",
                "triangles", "thr", "smash", "llvmpipe", "ratio");
    for (size_t pi = 0; pi < pts.size(); ++pi)
        for (int threads : o.threads) {
            const auto s = best.find({int(pi), "smash", threads});
            if (s == best.end()) continue;
            const auto l = best.find({int(pi), "llvmpipe", threads});
            char size[32];
            std::snprintf(size, sizeof size, "%dx%d", pts[pi].width, pts[pi].height);
            if (l == best.end())
                std::printf("%-10s %9lld %3d %10.3f %10s\n", size, (long long)pts[pi].triangles(), threads,
                            s->second.ms_median, "-");
            else
                std::printf("%-10s %9lld %3d %10.3f %10.3f %6.2fx\n", size, (long long)pts[pi].triangles(), threads,
                            s->second.ms_median, l->second.ms_median, l->second.ms_median / s->second.ms_median);
        }
    std::printf("wrote %s (python3 bench/scaling/plot_scaling.py %s draws the chart); load average now %s\n",
                o.csv.c_str(), o.csv.c_str(), load_average().c_str());
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "scaling: %s\n", e.what());
    return 1;
}
