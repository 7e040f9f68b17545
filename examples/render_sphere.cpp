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

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "sphere_scene.hpp"

int main(int argc, char** argv) {
    using namespace smash;
    std::string path = "out/sphere.exr";
    int width = 1920, height = 1080, threads = 0;
    CLI::App app("Renders the peer scene's sphere (docs/peer-scene.md) through the packet pipeline: a warm-up frame, "
                 "then 5 timed ones; writes the last to OUT.exr with a PNG preview beside it.",
                 "smash-render-sphere");
    app.add_option("out", path, "the EXR file (default out/sphere.exr)")->type_name("OUT.exr");
    CLI::Option* w =
        app.add_option("width", width, "image width (default 1920)")->check(CLI::Range(1, 16384))->type_name("W");
    CLI::Option* h =
        app.add_option("height", height, "image height (default 1080)")->check(CLI::Range(1, 16384))->type_name("H");
    w->needs(h), h->needs(w);
    app.add_option("threads", threads, "worker threads, 0 = all (default)")->check(CLI::Range(0, 1024))->type_name("K");
    app.set_version_flag("--version", version(), "print the version and exit");
    smash::tools::format_help(app, 16);
    if (const std::optional<int> rc = tools::parse(app, argc, argv)) return *rc;
    try {
        if (app.count("out") == 0) std::filesystem::create_directories("out");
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
                                        ? path.substr(0, path.size() - 4) + ".png"
                                        : path + ".png";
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
