// asset_load FILE [--rounds N] [--width W] [--height H] [--threads K] [--camera N]: how long an
// asset takes from file to pixels. Prints the load (parse, checks, world-space meshes; median and
// range over N loads), the scene's shader capture, the first frame (kernels compiled or loaded
// from the disk cache, then drawn: with the load and capture, the first pixel), and the median of
// the next frames. Figures only: nothing here passes or fails on time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <smash/assets/asset.hpp>
#include <smash/pipeline/pipeline.hpp>

#include "scenes/asset.hpp"

namespace {

using clock_type = std::chrono::steady_clock;
double ms_since(clock_type::time_point t) {
    return std::chrono::duration<double, std::milli>(clock_type::now() - t).count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
    using namespace smash;
    std::string file;
    int rounds = 5, width = 1920, height = 1080, threads = 0, camera = -1, frames = 5;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&] {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "asset_load: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return std::atoi(argv[++i]);
        };
        if (a == "--rounds") rounds = std::max(1, next());
        else if (a == "--width") width = std::max(1, next());
        else if (a == "--height") height = std::max(1, next());
        else if (a == "--threads") threads = std::max(0, next());
        else if (a == "--camera") camera = next();
        else if (a == "--frames") frames = std::max(1, next());
        else if (file.empty() && a[0] != '-') file = a;
        else {
            std::fprintf(stderr, "usage: asset_load FILE [--rounds N] [--width W] [--height H] [--threads K] [--camera "
                                 "N] [--frames F]\n");
            return 2;
        }
    }
    if (file.empty()) {
        std::fprintf(stderr, "usage: asset_load FILE ... (bench/assets/asset_generate writes a 1M-triangle .glb)\n");
        return 2;
    }
    try {
        const auto start = clock_type::now();
        std::vector<double> load_ms;
        assets::Asset asset;
        for (int r = 0; r < rounds; ++r) {
            const auto t = clock_type::now();
            assets::Asset a = assets::load(file);
            load_ms.push_back(ms_since(t));
            if (r == 0) asset = std::move(a);
        }
        const double first_load = load_ms.front();
        std::printf("loads (ms):");
        for (double v : load_ms) std::printf(" %.1f", v);
        std::printf("\n");
        std::printf("asset_load: %s: %zu meshes, %zu triangles, %zu vertices, %zu materials, %zu textures\n",
                    file.c_str(), asset.meshes.size(), asset.triangles(), asset.vertices(), asset.materials.size(),
                    asset.textures.size());
        std::printf("load: first %.1f ms, median of %d %.1f ms (range %.1f-%.1f ms), %.1f M triangles/s\n", first_load,
                    rounds, median(load_ms), *std::min_element(load_ms.begin(), load_ms.end()),
                    *std::max_element(load_ms.begin(), load_ms.end()), asset.triangles() / median(load_ms) / 1e3);

        // First pixel: the first load, the shader capture, the context and the first frame.
        auto t = clock_type::now();
        examples::AssetScene scene(std::move(asset), ir::Tier::Accurate, "", camera);
        const double capture_ms = ms_since(t);
        pipeline::ContextOptions o;
        o.width = width, o.height = height, o.threads = threads;
        t = clock_type::now();
        pipeline::Context ctx(o);
        scene.bind(ctx);
        examples::View view;
        view.width = width, view.height = height, view.camera = scene.default_camera();
        scene.prepare(view);
        const double context_ms = ms_since(t);
        t = clock_type::now();
        scene.frame(ctx);
        const double first_frame_ms = ms_since(t);
        std::vector<double> frame_ms;
        for (int k = 1; k <= frames; ++k) {
            view.t = k / 30.0;
            scene.prepare(view);
            t = clock_type::now();
            scene.frame(ctx);
            frame_ms.push_back(ms_since(t));
        }
        const pipeline::Stats& s = ctx.stats();
        std::printf("first pixel: %.1f ms = load %.1f + shader capture %.1f + context %.1f + first frame %.1f "
                    "(kernels compiled or read from the disk cache, then drawn)\n",
                    first_load + capture_ms + context_ms + first_frame_ms, first_load, capture_ms, context_ms,
                    first_frame_ms);
        std::printf("frames %dx%d, %d thread(s): median of %d %.1f ms (%llu fragments shaded in the last)\n", width,
                    height, ctx.threads(), frames, median(frame_ms), (unsigned long long)s.fragments_shaded);
        std::printf("%s\n", jit::cache_summary().c_str());
        (void)start;
    } catch (const Error& e) {
        std::fprintf(stderr, "asset_load: %s\n", e.what());
        return 2;
    }
    return 0;
}
