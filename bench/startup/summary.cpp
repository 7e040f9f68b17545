#include "summary.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>

namespace smash::startup {

namespace {

struct Stat {
    double median = 0, min = 0, max = 0;
};

Stat stat(std::vector<double> v) {
    if (v.empty()) return {};
    std::sort(v.begin(), v.end());
    const size_t h = v.size() / 2;
    return {v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]), v.front(), v.back()};
}

using Field = std::function<double(const ChildResult&)>;

Stat stat_of(const std::vector<ChildResult>& runs, const Field& f) {
    std::vector<double> v;
    for (const ChildResult& c : runs) v.push_back(f(c));
    return stat(v);
}

Field figure(const char* name) {
    return [name](const ChildResult& c) { return c.get(name); };
}

const Field first_pixel = [](const ChildResult& c) { return c.first_pixel_ms; };
// The first draw's own work: what it took besides waiting for compiles and cache loads (wall time,
// jit::CacheStats::wait_ms: a pair built in parallel counts once).
const Field draw_rest = [](const ChildResult& c) { return c.get("first_draw_ms") - c.get("wait_ms"); };

// The parts each renderer's breakdown lists, in order; "other" is what they leave of the total.
struct Part {
    const char* label;
    Field f;
};
const std::vector<Part> smash_parts = {
    {"load", [](const ChildResult& c) { return c.load_ms; }},
    {"init", [](const ChildResult& c) { return c.init_ms; }},
    {"scene", figure("scene_ms")},
    {"textures", figure("textures_ms")},
    {"capture", figure("capture_ms")},
    {"context", figure("context_ms")},
    {"compile", figure("wait_ms")},
    {"draw", draw_rest},
};
const std::vector<Part> llvmpipe_parts = {
    {"load", [](const ChildResult& c) { return c.load_ms; }},
    {"init", [](const ChildResult& c) { return c.init_ms; }},
    {"scene", figure("scene_ms")},
    {"context", figure("context_ms")},
    {"GLSL", figure("compile_ms")},
    {"draw+JIT", figure("first_draw_ms")},
};

void print_breakdown(const char* title, const std::vector<Part>& parts, const std::vector<const Config*>& rows,
                     peer::Shading s, const Results& r) {
    std::printf("  %-36s", title);
    for (const Part& p : parts) std::printf(" %8s", p.label);
    std::printf(" %8s | %9s %s\n", "other", "2nd frame", rows[0]->smash ? "  kernels compiled/loaded" : "");
    for (const Config* c : rows) {
        const auto& runs = r.frames.at({s, c->name});
        std::printf("  %-36s", c->name.c_str());
        double sum = 0;
        for (const Part& p : parts) {
            const double m = stat_of(runs, p.f).median;
            sum += m;
            std::printf(" %8.1f", m);
        }
        std::printf(" %8.1f | %9.1f", stat_of(runs, first_pixel).median - sum,
                    stat_of(runs, figure("second_frame_ms")).median);
        if (c->smash)
            std::printf("  %4.0f/%.0f", stat_of(runs, figure("kernels_compiled")).median,
                        stat_of(runs, figure("kernels_loaded")).median);
        std::printf("\n");
    }
}

void print_scene(const std::vector<Config>& configs, peer::Shading s, const Results& r) {
    const auto runs = [&](int id) -> const std::vector<ChildResult>& { return r.frames.at({s, configs[id].name}); };
    const double cold = stat_of(runs(lp_cold), first_pixel).median, warmed = stat_of(runs(lp_warm), first_pixel).median;
    std::printf("%s: spawn to first pixel, ms (%zu runs each)  median      min      max   /lp cold  /lp warm\n",
                peer::shading_name(s), runs(lp_cold).size());
    auto row = [&](int id) {
        const Stat st = stat_of(runs(id), first_pixel);
        std::printf("  %-36s %9.1f %8.1f %8.1f %9.2f %9.2f\n", configs[id].name.c_str(), st.median, st.min, st.max,
                    st.median / cold, st.median / warmed);
    };
    for (int id = 0; id < config_count; ++id) row(id);
    std::printf("\n%s: where the time goes, medians in ms (load: spawn to the preinit stamp; init: static\n"
                "constructors; scene: the bench's mesh and textures; capture: SmShader::load for shader files;\n"
                "other: the total's rest)\n",
                peer::shading_name(s));
    print_breakdown("smash", smash_parts,
                    {&configs[empty_auto], &configs[empty_full], &configs[empty_quick], &configs[empty_interpret],
                     &configs[warm], &configs[files_empty], &configs[files_warm]},
                    s, r);
    print_breakdown("llvmpipe", llvmpipe_parts, {&configs[lp_cold], &configs[lp_warm]}, s, r);
    std::printf("\n");
}

void print_compiles(const std::vector<Config>& configs, const Results& r) {
    const auto& c = r.compiles;
    std::printf(
        "compile ms per shader: jit::compile, cache off, Kernel::compile_ms (median, min-max of %zu processes)\n",
        c.size());
    std::printf("  %-18s %26s %26s %26s %10s\n", "shader", "Interpret", "Quick", "Full", "Quick/Full");
    for (const char* name : {"vertex", "phong", "marble"}) {
        const Stat i = stat_of(c, figure(("compile_interpret_" + std::string(name) + "_ms").c_str()));
        const Stat q = stat_of(c, figure(("compile_quick_" + std::string(name) + "_ms").c_str()));
        const Stat f = stat_of(c, figure(("compile_full_" + std::string(name) + "_ms").c_str()));
        std::printf("  %-18s %9.3f (%6.3f-%6.3f) %9.1f (%6.1f-%6.1f) %9.1f (%6.1f-%6.1f) %10.2f\n", name, i.median,
                    i.min, i.max, q.median, q.min, q.max, f.median, f.min, f.max, q.median / f.median);
    }
    std::printf("  (Interpret: preparing the program for smash's interpreter, no LLVM)\n");
    const Stat w = stat_of(c, figure("first_compile_wall_ms")), k = stat_of(c, figure("first_compile_ms"));
    std::printf("  a process's first compile (vertex, Quick): %.1f ms wall, %.1f ms of it in Kernel::compile_ms\n"
                "  (the rest starts the JIT)\n\n",
                w.median, k.median);
    (void)configs;
}

// The pair of kernels a first frame waits for, as the pipeline compiles them, against llvmpipe's
// compile: GLSL link plus what its first draw takes over its second (its LLVM compile).
void print_pair(const std::vector<Config>& configs, const std::vector<peer::Shading>& scenes, const Results& r) {
    std::printf(
        "the first frame's compiles, ms (median): smash's pair as the pipeline compiles it at the first draw,\n"
        "empty cache, until both are ready (jit::cache_stats wait_ms: wall time, the two compile in parallel);\n"
        "llvmpipe cold: GLSL link + first draw - second frame\n");
    std::printf("  %-8s %10s %10s %10s %10s %14s %8s %8s %8s\n", "scene", "Auto", "Interpret", "Quick", "Full",
                "llvmpipe cold", "Auto/lp", "Quick/lp", "Full/lp");
    for (peer::Shading s : scenes) {
        const auto compile = [&](int id) {
            return stat_of(r.frames.at({s, configs[id].name}), figure("wait_ms")).median;
        };
        const double lp = stat_of(r.frames.at({s, configs[lp_cold].name}), [](const ChildResult& c) {
                              return c.get("compile_ms") + c.get("first_draw_ms") - c.get("second_frame_ms");
                          }).median;
        const double a = compile(empty_auto), i = compile(empty_interpret), q = compile(empty_quick),
                     f = compile(empty_full);
        std::printf("  %-8s %10.2f %10.2f %10.1f %10.1f %14.1f %8.3f %8.2f %8.2f\n", peer::shading_name(s), a, i, q, f,
                    lp, a / lp, q / lp, f / lp);
    }
    std::printf("\n");
}

void print_targets(const std::vector<Config>& configs, const Results& r) {
    const auto fp = [&](int i) {
        return stat_of(r.frames.at({peer::Shading::phong, configs[i].name}), first_pixel).median;
    };
    const double pair =
        stat_of(r.frames.at({peer::Shading::phong, configs[empty_auto].name}), figure("wait_ms")).median;
    auto line = [](const char* what, double v, const char* unit, bool met) {
        std::printf("  %-58s %8.2f %-3s %s\n", what, v, unit, met ? "met" : "not met");
    };
    std::printf("start-up targets, phong (medians; reported, never a failure)\n");
    const double per_kernel =
        stat_of(r.frames.at({peer::Shading::phong, configs[warm].name}), [](const ChildResult& c) {
            return c.get("cache_load_ms") / std::max(1.0, c.get("kernels_loaded"));
        }).median;
    line("warm cache: a kernel ready (read, verify, link) in <= 1 ms", per_kernel, "ms", per_kernel <= 1);
    line("warm cache: first pixel <= 40 ms after process start", fp(warm), "ms", fp(warm) <= 40);
    line("warm cache: <= 0.5x llvmpipe with its warm disk cache", fp(warm) / fp(lp_warm), "x",
         fp(warm) / fp(lp_warm) <= 0.5);
    line("empty cache (Auto): first pixel <= 0.5x llvmpipe cold", fp(empty_auto) / fp(lp_cold), "x",
         fp(empty_auto) / fp(lp_cold) <= 0.5);
    line("empty cache (Auto): the pair usable (wall) <= 15 ms", pair, "ms", pair <= 15);
}

}  // namespace

void print_summary(const Options& o, const std::vector<Config>& configs, const Results& r) {
    const Stat sp = stat_of(r.spawn, [](const ChildResult& c) { return c.load_ms + c.init_ms; });
    const Stat ll = stat_of(r.spawn_llvm, [](const ChildResult& c) { return c.load_ms; });
    const Stat li = stat_of(r.spawn_llvm, [](const ChildResult& c) { return c.init_ms; });
    std::printf("spawn floor: an empty program (startup_null), spawn to main: %.2f ms median (%.2f-%.2f)\n", sp.median,
                sp.min, sp.max);
    std::printf(
        "libLLVM.so.19 alone (startup_null_llvm): load %.1f ms (%.1f-%.1f), static init %.1f ms (%.1f-%.1f)\n\n",
        ll.median, ll.min, ll.max, li.median, li.min, li.max);
    for (peer::Shading s : o.scenes) print_scene(configs, s, r);
    print_compiles(configs, r);
    print_pair(configs, o.scenes, r);
    if (std::find(o.scenes.begin(), o.scenes.end(), peer::Shading::phong) != o.scenes.end()) print_targets(configs, r);
}

}  // namespace smash::startup
