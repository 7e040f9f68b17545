// How fast does the packet pipeline render the peer scene (docs/peer-scene.md's sphere, 1920x1080,
// the paper's Phong vertex shader and an untextured Phong fragment shader), on 1 and 2 threads?
// Prints vertices/s, triangles/s and shaded fragments/s, the median time per frame over at
// least 20 frames after warm-up, the skipped work, and the 2-thread speedup (target >= 1.8x).
// With --benchmark_* arguments it also runs the same frames as Google Benchmark cases.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "sphere_scene.hpp"

using namespace smash;

namespace {

constexpr int width = 1920, height = 1080;

struct Result {
    double ms = 0;  // median
    double best = 0;
    pipeline::Stats stats;  // one frame's
};

Result measure(examples::SphereScene& scene, int threads, int frames) {
    pipeline::ContextOptions o;
    o.width = width, o.height = height, o.threads = threads;
    pipeline::Context ctx(o);
    scene.bind(ctx);
    for (int i = 0; i < 3; ++i) scene.frame(ctx);  // compile kernels, grow buffers, fault pages in
    std::vector<double> ms;
    Result r;
    for (int i = 0; i < frames; ++i) {
        ctx.reset_stats();
        const auto t0 = std::chrono::steady_clock::now();
        scene.frame(ctx);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        r.stats = ctx.stats();
    }
    std::sort(ms.begin(), ms.end());
    r.ms = ms[ms.size() / 2];
    r.best = ms.front();
    return r;
}

void print(int threads, const Result& r) {
    const pipeline::Stats& s = r.stats;
    const double per_s = 1000.0 / r.ms;
    std::printf("%d thread(s): %.2f ms/frame (median, best %.2f) | %.1f M vertices/s, %.1f M triangles/s, "
                "%.1f M shaded fragments/s\n",
                threads, r.ms, r.best, s.vertices_shaded * per_s * 1e-6, s.triangles_in * per_s * 1e-6,
                s.fragments_shaded * per_s * 1e-6);
}

void frame_benchmark(benchmark::State& state, examples::SphereScene* scene) {
    pipeline::ContextOptions o;
    o.width = width, o.height = height, o.threads = int(state.range(0));
    pipeline::Context ctx(o);
    scene->bind(ctx);
    scene->frame(ctx);
    for (auto _ : state) {
        ctx.reset_stats();
        scene->frame(ctx);
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(ctx.stats().fragments_shaded));
    state.counters["triangles"] = double(ctx.stats().triangles_in);
    state.counters["fragments"] = double(ctx.stats().fragments_shaded);
}

}  // namespace

int main(int argc, char** argv) {
    examples::SphereScene scene;
    bool gbench = false;
    for (int i = 1; i < argc; ++i) gbench |= std::strncmp(argv[i], "--benchmark", 11) == 0;
    if (gbench) {
        benchmark::RegisterBenchmark("PipelineFrame/sphere_1920x1080", frame_benchmark, &scene)
            ->Arg(1)
            ->Arg(2)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        benchmark::Initialize(&argc, argv);
        benchmark::RunSpecifiedBenchmarks();
        benchmark::Shutdown();
        return 0;
    }
    constexpr int frames = 25;
    std::printf(
        "pipeline_throughput: docs/peer-scene.md sphere (%zu vertices, %zu triangles), %dx%d, median of %d frames "
        "after 3 warm-up frames\n",
        scene.mesh.vertex_count(), scene.mesh.indices.size() / 3, width, height, frames);
    const Result one = measure(scene, 1, frames);
    print(1, one);
    const Result two = measure(scene, 2, frames);
    print(2, two);
    const pipeline::Stats& s = one.stats;
    std::printf(
        "work per frame: %llu vertices shaded, %llu triangles in, %llu binned, %llu fragments covered, %llu shaded "
        "(%llu kernel lanes in %llu calls), %llu written; %llu (triangle, tile) bin entries; 4x4 blocks: %llu tested, "
        "%llu shaded\n",
        (unsigned long long)s.vertices_shaded, (unsigned long long)s.triangles_in,
        (unsigned long long)s.triangles_binned, (unsigned long long)s.fragments_covered,
        (unsigned long long)s.fragments_shaded, (unsigned long long)s.lanes_shaded,
        (unsigned long long)s.fragment_kernel_calls, (unsigned long long)s.fragments_written,
        (unsigned long long)s.bin_entries, (unsigned long long)s.blocks_tested, (unsigned long long)s.blocks_shaded);
    std::printf(
        "skipped per frame: %llu culled triangles (culling is off in this scene), %llu off-screen, %llu zero-area, "
        "%llu without samples; %llu of %llu tiles empty (not visited); %llu bin entries hidden behind the "
        "depth buffer (not rasterized); %llu fragments rejected by early z and %llu covered again later in "
        "their tile (not shaded); %llu vertex output words not computed, %llu interpolations skipped\n",
        (unsigned long long)s.triangles_culled, (unsigned long long)s.triangles_offscreen,
        (unsigned long long)s.triangles_zero_area, (unsigned long long)s.triangles_no_samples,
        (unsigned long long)s.tiles_empty, (unsigned long long)(s.tiles_empty + s.tiles_visited),
        (unsigned long long)s.triangles_hidden, (unsigned long long)s.fragments_early_z_rejected,
        (unsigned long long)s.fragments_overdrawn, (unsigned long long)s.vertex_words_skipped,
        (unsigned long long)s.interpolations_skipped);
    std::printf("2 threads / 1 thread speedup: %.2fx (target >= 1.8x)\n", one.ms / two.ms);
    return 0;
}
