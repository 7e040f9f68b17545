// smash-tbb-render [SCENE [WIDTH HEIGHT [FRAMES]]] (--help, --version): a host renderer that runs its own work on a
// oneTBB task arena draws an example scene with smash's tiles on the same arena
// (examples/tbb_executor.hpp), frame after frame, alternating with a context on smash's own
// threads; both get as many threads. While smash draws, the host's own tasks (a tone-mapping pass
// over the other context's frame) run in the arena too. Prints each way's median frame time
// (after frame 0, which compiles the kernels) and exits 1 if any frame differs from the built-in
// pool's in any bit.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <oneapi/tbb/parallel_invoke.h>

#include "cli.hpp"

#include "scenes/scene.hpp"
#include "tbb_executor.hpp"

using namespace smash;

int main(int argc, char** argv) {
    std::string name = "phong";
    int width = 640, height = 360, frames = 5;
    CLI::App app("Draws an example scene with smash's tiles as tasks of a oneTBB arena, beside the host's own tasks, "
                 "alternating with a context on smash's own threads, and checks every frame is the same bits.",
                 "smash-tbb-render");
    app.add_option("scene", name, "an example scene (default phong)")->type_name("SCENE");
    app.add_option("width", width, "image width (default 640)")->check(CLI::Range(1, 16384))->type_name("W");
    app.add_option("height", height, "image height (default 360)")->check(CLI::Range(1, 16384))->type_name("H");
    app.add_option("frames", frames, "frames of each kind (default 5)")->check(CLI::Range(1, 100000))->type_name("N");
    app.set_version_flag("--version", version(), "print the version and exit");
    smash::tools::format_help(app, 16);
    if (const std::optional<int> rc = tools::parse(app, argc, argv)) return *rc;
    try {
        tbb::task_arena arena(2);
        auto executor = std::make_shared<examples::TbbExecutor>(arena);
        pipeline::ContextOptions own, hosted;
        own.width = hosted.width = width, own.height = hosted.height = height;
        own.threads = arena.max_concurrency();
        hosted.executor = executor;
        pipeline::Context a(own), b(hosted);
        std::unique_ptr<examples::Scene> sa = examples::make_scene(name, ir::Tier::Accurate);
        std::unique_ptr<examples::Scene> sb = examples::make_scene(name, ir::Tier::Accurate);
        sa->bind(a), sb->bind(b);
        std::vector<float> tone(size_t(width) * height);
        std::vector<double> ms_own, ms_hosted;
        int differ = 0;
        for (int f = 0; f < frames; ++f) {
            examples::View view;
            view.width = width, view.height = height, view.camera = sa->default_camera(), view.t = 0.3 * f;
            sa->prepare(view), sb->prepare(view);
            auto t0 = std::chrono::steady_clock::now();
            sa->frame(a);
            auto t1 = std::chrono::steady_clock::now();
            // The host's own work and smash's frame, side by side in one arena.
            arena.execute([&] {
                tbb::parallel_invoke([&] { sb->frame(b); },
                                     [&] {
                                         const auto c = a.framebuffer().color();
                                         tbb::parallel_for(size_t(0), tone.size(),
                                                           [&](size_t i) { tone[i] = c[4 * i] / (1.0f + c[4 * i]); });
                                     });
            });
            auto t2 = std::chrono::steady_clock::now();
            ms_own.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
            ms_hosted.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
            const auto ca = a.framebuffer().color(), cb = b.framebuffer().color();
            const auto za = a.framebuffer().depth(), zb = b.framebuffer().depth();
            const bool same = std::memcmp(ca.data(), cb.data(), ca.size_bytes()) == 0 &&
                              std::memcmp(za.data(), zb.data(), za.size_bytes()) == 0;
            if (!same) ++differ;
            std::printf("frame %d: smash's threads %.2f ms, oneTBB arena (with the host's tone map) %.2f ms, %s\n", f,
                        ms_own.back(), ms_hosted.back(), same ? "same bits" : "DIFFERENT");
        }
        // Frame 0 compiles the kernels (the first context's draw) and is left out where there are more.
        if (frames > 1) ms_own.erase(ms_own.begin()), ms_hosted.erase(ms_hosted.begin());
        std::sort(ms_own.begin(), ms_own.end());
        std::sort(ms_hosted.begin(), ms_hosted.end());
        std::printf("%s %dx%d, %d threads: median %.2f ms on smash's threads, %.2f ms in the oneTBB arena; %d of %d "
                    "frames differ\n",
                    name.c_str(), width, height, arena.max_concurrency(), ms_own[ms_own.size() / 2],
                    ms_hosted[ms_hosted.size() / 2], differ, frames);
        return differ ? 1 : 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "smash-tbb-render: %s\n", e.what());
        return 1;
    }
}
