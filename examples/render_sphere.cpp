// smash-render-sphere [out.exr] [width height] [threads]: the docs/peer-scene.md sphere with the paper's
// Phong vertex shader and an untextured Phong fragment shader, rendered by the packet pipeline
// to an OpenEXR file (default out/sphere.exr, 1920x1080, all hardware threads).
// smash-render-sphere --version prints the version, --help the usage; a bad number is exit 2.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "sphere_scene.hpp"

int main(int argc, char** argv) {
    using namespace smash;
    const char* usage = "usage: smash-render-sphere [OUT.exr [WIDTH HEIGHT [THREADS]]] | --help | --version\n";
    if (argc == 2 && std::string(argv[1]) == "--version") {
        std::printf("smash-render-sphere %s\n", version());
        return 0;
    }
    if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
        std::printf("%sRenders the peer scene's sphere (docs/peer-scene.md) through the packet pipeline: a warm-up frame,\n"
                    "then 5 timed ones; writes the last to OUT.exr (default out/sphere.exr, 1920x1080, all\n"
                    "hardware threads) with a PNG preview beside it.\n", usage);
        return 0;
    }
    // Whole numbers or nothing: atoi would take "abc" for 0.
    auto number = [&](int i, int lo, int hi, int fallback) {
        if (argc <= i) return fallback;
        char* end = nullptr;
        const long v = std::strtol(argv[i], &end, 10);
        if (!*argv[i] || *end || v < lo || v > hi) {
            std::fprintf(stderr, "smash-render-sphere: '%s' is not a whole number in [%d, %d]\n%s", argv[i], lo, hi, usage);
            std::exit(2);
        }
        return int(v);
    };
    const std::string path = argc > 1 ? argv[1] : "out/sphere.exr";
    if (argc > 1 && (path.empty() || path[0] == '-')) {
        std::fprintf(stderr, "smash-render-sphere: '%s' is not an output file or option\n%s", path.c_str(), usage);
        return 2;
    }
    if (argc > 5 || argc == 3) {
        std::fprintf(stderr, "smash-render-sphere: give WIDTH and HEIGHT together, THREADS last\n%s", usage);
        return 2;
    }
    const int width = number(2, 1, 16384, 1920), height = number(3, 1, 16384, 1080);
    const int threads = number(4, 0, 1024, 0);
    try {
        if (argc <= 1) std::filesystem::create_directories("out");
        pipeline::ContextOptions options;
        options.width = width, options.height = height, options.threads = threads;
        pipeline::Context ctx(options);
        examples::SphereScene scene;
        scene.bind(ctx);
        scene.frame(ctx);  // warm-up: compiles the kernels, grows the buffers
        constexpr int frames = 5;
        std::vector<double> ms;
        for (int f = 0; f < frames; ++f) {
            ctx.reset_stats();
            const auto t0 = std::chrono::steady_clock::now();
            scene.frame(ctx);
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        const pipeline::Stats& s = ctx.stats();
        pipeline::ExrOptions exr;
        exr.depth = true;
        exr.description = "scene=peer-sphere stacks=201 slices=250 r=0.75 " + std::to_string(width) + "x" +
                          std::to_string(height) + " threads=" + std::to_string(ctx.threads()) +
                          " vertex=phong0 fragment=phong1_untextured depth=less cull=off";
        ctx.write_exr(path, exr);
        // A tone-mapped PNG preview beside the EXR.
        const std::string preview = path.size() > 4 && path.substr(path.size() - 4) == ".exr"
                                        ? path.substr(0, path.size() - 4) + ".png" : path + ".png";
        pipeline::write_png_preview(preview, ctx.framebuffer());
        size_t covered = 0;
        const auto& rgba = ctx.framebuffer().color();
        for (size_t i = 3; i < rgba.size(); i += 4) covered += rgba[i] > 0;
        std::printf("%s: %dx%d, %d thread(s), %.2f ms/frame (median of %d)\n", path.c_str(), width, height,
                    ctx.threads(), ms[frames / 2], frames);
        std::printf("vertices %llu, triangles %llu (binned %llu, culled %llu, off-screen %llu, zero-area %llu, "
                    "no samples %llu)\n",
                    (unsigned long long)s.vertices_shaded, (unsigned long long)s.triangles_in,
                    (unsigned long long)s.triangles_binned, (unsigned long long)s.triangles_culled,
                    (unsigned long long)s.triangles_offscreen, (unsigned long long)s.triangles_zero_area,
                    (unsigned long long)s.triangles_no_samples);
        std::printf("tiles visited %llu, empty %llu; fragments covered %llu, early-z rejected %llu, shaded %llu "
                    "(%llu lanes), written %llu; covered pixels %zu\n",
                    (unsigned long long)s.tiles_visited, (unsigned long long)s.tiles_empty,
                    (unsigned long long)s.fragments_covered, (unsigned long long)s.fragments_early_z_rejected,
                    (unsigned long long)s.fragments_shaded, (unsigned long long)s.lanes_shaded,
                    (unsigned long long)s.fragments_written, covered);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "smash-render-sphere: %s\n", e.what());
        return 1;
    }
}
