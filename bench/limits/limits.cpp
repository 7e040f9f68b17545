// limits: the machine's limit for the PEER_SCENE frames (docs/peer-scene.md) beside smash's own
// frame, in one run: hand-written SIMD loops (AVX-512 or AVX2, kernels_*.cpp) for the clear of the
// 1920x1080 RGBA32F + depth framebuffer, the vertex shader over the sphere's vertices and the phong
// or marble shading of the fragments smash's frame shades, each the median of --reps repetitions at
// 1 and 2 threads; then smash's frame (bench/peer's SmashRenderer) as many times, alternating with
// the loops in every round. Prints figures; asserts no speed.
#include <algorithm>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "inputs.hpp"
#include "kernels.hpp"
#include "peer_cli.hpp"
#include "smash_peer.hpp"

using namespace smash;
using namespace smash::limits;
using peer::Shading;

namespace {

struct Options {
    int reps = 21, rounds = 3, warmup = 3;
    std::vector<int> threads{1, 2};
    std::string isa = "auto";
};

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("The machine's limit for the PEER_SCENE phong and marble frames (hand-written SIMD clear, vertex "
                 "and fragment loops) beside smash's frame, alternated in each round.",
                 "limits");
    app.add_option("--reps", o.reps,
                   "repetitions of each loop and smash frames per round, the median is reported "
                   "(at least 20; default 21)")
        ->check(CLI::Range(20, 100000).description(""))
        ->type_name("N");
    app.add_option("--rounds", o.rounds, "rounds, each timing every loop and then smash (default 3)")
        ->check(CLI::Range(1, 1000).description(""))
        ->type_name("N");
    app.add_option("--warmup", o.warmup, "untimed repetitions before each timed set (default 3)")
        ->check(CLI::Range(1, 1000).description(""))
        ->type_name("N");
    peer::add_threads(app, o.threads);
    app.add_option("--isa", o.isa,
                   "the loops' instruction set: auto (AVX-512 where the CPU has it, else AVX2), "
                   "avx512, avx2 (forced, also on an AVX-512 CPU) or both")
        ->check(CLI::IsMember({"auto", "avx512", "avx2", "both"}));
    peer::parse_or_exit(app, argc, argv);
    return o;
}

bool has_avx512() {
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512vbmi");
}
bool has_avx2() {
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
}

std::vector<const Kernels*> choose(const std::string& isa) {
    const bool v4 = has_avx512(), v3 = has_avx2();
    auto need = [](bool ok, const char* what) {
        if (!ok)
            throw std::runtime_error(std::string("--isa: this CPU lacks ") + what +
                                     "; give --isa auto to run the widest loops it has");
    };
    if (isa == "avx512") return need(v4, "AVX-512 (F, BW, DQ, VL, VBMI)"), std::vector{&kernels_avx512()};
    if (isa == "avx2") return need(v3, "AVX2, FMA and BMI2"), std::vector{&kernels_avx2()};
    if (isa == "both")
        return need(v4, "AVX-512 (F, BW, DQ, VL, VBMI)"), std::vector{&kernels_avx512(), &kernels_avx2()};
    need(v3, "AVX2, FMA and BMI2 (the narrowest loops here)");
    return {v4 ? &kernels_avx512() : &kernels_avx2()};
}

// n threads (this one and n - 1 std::threads) that run one job, each on its part, and wait for all.
class Team {
public:
    explicit Team(int n) : n_(n), start_(n), done_(n) {
        for (int i = 1; i < n; ++i)
            workers_.emplace_back([this, i] {
                for (;;) {
                    start_.arrive_and_wait();
                    if (quit_) return;
                    job_(i);
                    done_.arrive_and_wait();
                }
            });
    }
    ~Team() {
        quit_ = true;
        start_.arrive_and_wait();
        for (std::thread& t : workers_) t.join();
    }
    int size() const { return n_; }
    void run(const std::function<void(int)>& job) {
        if (n_ == 1) return job(0);
        job_ = job;
        start_.arrive_and_wait();
        job(0);
        done_.arrive_and_wait();
    }

private:
    int n_;
    std::barrier<> start_, done_;
    std::function<void(int)> job_;
    bool quit_ = false;
    std::vector<std::thread> workers_;
};

// [begin, end) of part i of n over [0, count), boundaries multiples of `align`.
std::pair<int64_t, int64_t> part(int64_t count, int i, int n, int64_t align = 1) {
    auto at = [&](int k) { return std::min(count, (count * k / n + align - 1) / align * align); };
    return {at(i), at(i + 1)};
}

double median_ms(Team& team, int warmup, int reps, const std::function<void(int)>& job) {
    for (int i = 0; i < warmup; ++i) team.run(job);
    std::vector<double> ms;
    for (int i = 0; i < reps; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        team.run(job);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
}

std::string cpu_model() {
    std::ifstream f("/proc/cpuinfo");
    for (std::string line; std::getline(f, line);)
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "?";
}
std::string load_average() {
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
}
std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
    return buf;
}

// Everything one scene's loops need, for one instruction set.
struct SceneLoops {
    const Kernels* k;
    Spans spans;
    FragmentJob fragment;
};

struct Row {
    double clear = 0, vertex = 0, fragments = 0, stream = 0, smash = 0;
    double limit() const { return clear + vertex + fragments; }
};

}  // namespace

int main(int argc, char** argv) try {
    const Options o = parse(argc, argv);
    const std::vector<const Kernels*> isas = choose(o.isa);
    const peer::PeerScene scene = peer::make_peer_scene();
    const Textures tex = make_textures(scene);
    peer::SmashRenderer smash_renderer(scene);
    std::printf("limits: %s, %u hardware threads, %s; load average %s\n", cpu_model().c_str(),
                std::thread::hardware_concurrency(), utc_now().c_str(), load_average().c_str());
    std::printf("PEER_SCENE %dx%d, %d triangles, %d vertices; %d rounds, each: per scene and thread count the loops "
                "(%d warm-up + median of %d), then smash (%d warm-up + median of %d frames, accurate tier)\n",
                scene.width, scene.height, scene.triangle_count(), scene.vertex_count(), o.rounds, o.warmup, o.reps,
                o.warmup, o.reps);

    Framebuffer fb{nullptr, nullptr, scene.width, scene.height};
    AlignedFloats colour(size_t(scene.width) * scene.height * 4), depth(size_t(scene.width) * scene.height);
    fb.colour = colour.get(), fb.depth = depth.get();
    const int64_t vertices = scene.vertex_count(), stride = (vertices + 15) / 16 * 16;
    AlignedFloats vertex_out(size_t(vertex_output_count) * stride);
    VertexJob vj;
    vj.vertices = scene.vertices.data(), vj.count = vertices, vj.stride = stride, vj.out = vertex_out.get();
    std::memcpy(vj.modelview, &scene.modelview[0][0], sizeof vj.modelview);
    std::memcpy(vj.perspective, &scene.perspective[0][0], sizeof vj.perspective);
    std::memcpy(vj.normal_matrix, &scene.normal_matrix[0][0], sizeof vj.normal_matrix);
    std::memcpy(vj.light_position, &scene.light_position[0], sizeof vj.light_position);
    std::memcpy(vj.light_color, &scene.light_color[0], sizeof vj.light_color);

    // One smash frame per scene gives the fragments it shades and the pixels it covers.
    const Shading scenes[] = {Shading::phong, Shading::marble};
    std::map<Shading, std::vector<SceneLoops>> loops;
    std::map<Shading, peer::Image> smash_frames;
    for (Shading s : scenes) {
        peer::Image& frame = smash_frames[s];
        const peer::SmashTiming t = smash_renderer.render(s, 1, false, frame, 1, 1);
        const size_t at = t.stats.find("octaves_skipped ");
        const long long octaves_skipped = at == std::string::npos ? -1 : std::atoll(t.stats.c_str() + at + 16);
        std::printf("%s: smash shades %lld fragments (%lld lanes) over %lld covered pixels; early z rejected %lld, "
                    "overdrawn (not shaded) %lld, octaves skipped %lld\n",
                    peer::shading_name(s), (long long)t.fragments_shaded, (long long)t.lanes_shaded,
                    (long long)frame.covered_count(), (long long)t.fragments_early_z_rejected,
                    (long long)t.fragments_overdrawn, octaves_skipped);
        for (const Kernels* k : isas) {
            SceneLoops l{k, make_spans(scene, frame, s, k->lanes, t.fragments_shaded), {}};
            FragmentJob& j = l.fragment;
            j.pixel = l.spans.pixel.data(), j.mask = l.spans.mask.data(), j.inputs = l.spans.inputs.get(), j.fb = fb;
            j.kd_texels = tex.kd.data(), j.ks_texels = tex.ks.data(), j.level_offset = tex.level_offset.data();
            j.kd_tab = tex.kd_tab.data(), j.ks_tab = tex.ks_tab.data(), j.perm512 = tex.perm512.data();
            j.perm_bytes = tex.perm_bytes;
            const glm::dmat3& a = scene.marble_a;
            const double entries[6] = {a[0][0], a[1][1], a[2][2], a[1][0], a[2][0], a[2][1]};
            for (int e = 0; e < 6; ++e) j.marble_a[e] = float(entries[e]);
            j.marble_scale = float(scene.marble_scale);
            size_t magnified = 0;  // phong: spans whose lanes all read level 0 alone
            for (size_t i = 0; i < l.spans.count(); ++i) {
                bool all = true;
                for (int lane = 0; lane < k->lanes; ++lane)
                    all = all && l.spans.inputs.get()[(i * input_count + in_rho2) * k->lanes + lane] <= 1.0f;
                magnified += all;
            }
            std::printf("  %s loops (%d lanes): %lld fragments in %zu spans (%lld lanes, %.1f%% of them on)", k->name,
                        k->lanes, (long long)l.spans.fragments, l.spans.count(), (long long)l.spans.count() * k->lanes,
                        100.0 * l.spans.fragments / (double(l.spans.count()) * k->lanes));
            if (s == Shading::phong)
                std::printf(", %.1f%% of the spans magnified whole", 100.0 * magnified / l.spans.count());
            std::printf("\n");
            loops[s].push_back(std::move(l));
        }
    }

    // The loops' frame against smash's: the same shading up to the analytic inputs (exact sphere,
    // per-pixel vertex shading) and the approximations of README "What the loops compute".
    for (Shading s : scenes)
        for (SceneLoops& l : loops[s]) {
            ClearJob c{fb, 0, fb.height, {0, 0, 0, 0}, 1};
            l.k->clear(c);
            FragmentJob j = l.fragment;
            j.begin = 0, j.end = int64_t(l.spans.count());
            (s == Shading::phong ? l.k->phong : l.k->marble)(j);
            peer::Image img;
            img.resize(fb.width, fb.height);
            std::memcpy(img.rgba.data(), fb.colour, img.rgba.size() * sizeof(float));
            const peer::ImageDiff d = peer::compare(img, smash_frames[s]);
            std::printf(
                "%s, %s loops' frame vs smash's: RMSE %.2e, max abs %.2e (peak %.3f), coverage differences %lld\n",
                peer::shading_name(s), l.k->name, d.rmse, d.max_abs, d.peak,
                (long long)(d.only_in_test + d.only_in_reference));
        }

    // results[scene][threads][isa] per round
    std::map<std::tuple<Shading, int, std::string>, std::vector<Row>> results;
    for (int round = 0; round < o.rounds; ++round) {
        std::printf("round %d (load average %s)\n", round + 1, load_average().c_str());
        for (Shading s : scenes)
            for (int threads : o.threads) {
                Team team(threads);
                double smash_ms = 0;
                std::vector<Row> rows;
                for (SceneLoops& l : loops[s]) {
                    const Kernels& k = *l.k;
                    Row r;
                    r.clear = median_ms(team, o.warmup, o.reps, [&](int i) {
                        const auto [b, e] = part(fb.height, i, threads);
                        k.clear(ClearJob{fb, int(b), int(e), {0, 0, 0, 0}, 1});
                    });
                    r.vertex = median_ms(team, o.warmup, o.reps, [&](int i) {
                        VertexJob j = vj;
                        std::tie(j.begin, j.end) = part(vertices, i, threads, 16);
                        k.vertex(j);
                    });
                    auto fragments = [&](void (*fn)(const FragmentJob&)) {
                        return median_ms(team, o.warmup, o.reps, [&, fn](int i) {
                            FragmentJob j = l.fragment;
                            std::tie(j.begin, j.end) = part(int64_t(l.spans.count()), i, threads);
                            fn(j);
                        });
                    };
                    r.fragments = fragments(s == Shading::phong ? k.phong : k.marble);
                    r.stream = fragments(k.stream);
                    rows.push_back(r);
                }
                peer::Image frame;
                smash_ms = smash_renderer.render(s, threads, false, frame, o.reps, o.warmup).median_ms;
                for (size_t i = 0; i < rows.size(); ++i) {
                    Row& r = rows[i];
                    r.smash = smash_ms;
                    const char* name = loops[s][i].k->name;
                    std::printf("  %-6s %dT %-6s clear %6.3f  vertex %6.3f  fragments %6.3f (memory %6.3f)  limit "
                                "%6.3f ms | smash %7.3f ms = %5.2fx\n",
                                peer::shading_name(s), threads, name, r.clear, r.vertex, r.fragments, r.stream,
                                r.limit(), r.smash, r.smash / r.limit());
                    results[{s, threads, name}].push_back(r);
                }
            }
    }

    std::printf("\nbest of %d rounds (each column's fastest round median; ratio: best smash / best limit, then the "
                "range of the rounds' ratios); ms, load average now %s\n",
                o.rounds, load_average().c_str());
    std::printf("%-7s %7s %-6s %7s %7s %9s %7s %7s %8s %7s %13s\n", "scene", "threads", "isa", "clear", "vertex",
                "fragments", "memory", "limit", "smash", "ratio", "rounds");
    for (const auto& [key, rounds] : results) {
        Row best = rounds.front();
        double lo = 1e30, hi = 0;
        for (const Row& r : rounds) {
            best.clear = std::min(best.clear, r.clear), best.vertex = std::min(best.vertex, r.vertex);
            best.fragments = std::min(best.fragments, r.fragments), best.stream = std::min(best.stream, r.stream);
            best.smash = std::min(best.smash, r.smash);
            lo = std::min(lo, r.smash / r.limit()), hi = std::max(hi, r.smash / r.limit());
        }
        const auto& [s, threads, name] = key;
        std::printf("%-7s %7d %-6s %7.3f %7.3f %9.3f %7.3f %7.3f %8.3f %6.2fx %5.2f-%5.2fx\n", peer::shading_name(s),
                    threads, name.c_str(), best.clear, best.vertex, best.fragments, best.stream, best.limit(),
                    best.smash, best.smash / best.limit(), lo, hi);
    }
    std::printf("limit = clear + vertex + fragments; memory: the fragment loop's reads and writes alone (in "
                "fragments); smash: its frame (clear + draw + finish)\n");
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "limits: %s\n", e.what());
    return 1;
}
