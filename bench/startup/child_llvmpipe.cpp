// startup_child_llvmpipe: one process start to first pixel with Mesa's llvmpipe through OSMesa,
// for the startup parent: the PEER_SCENE frame drawn once by bench/peer's LlvmpipeRenderer, and
// each part of the way there. Its disk cache comes from the environment the parent sets
// (MESA_SHADER_CACHE_DISABLE, MESA_SHADER_CACHE_DIR), its threads from LP_NUM_THREADS.
#include "child_args.hpp"
#include "llvmpipe.hpp"
#include "report.hpp"

using namespace smash;
using namespace smash::startup;

int main(int argc, char** argv) {
    const int64_t main_ns = now_ns();
    const ChildArgs args = parse_child_args(argc, argv);
    if (args.compile) child_usage(argv[0], "--compile is the smash child's");
    report_process_start(main_ns);
    int64_t t = now_ns();
    const peer::PeerScene scene = peer::make_peer_scene(args.width, args.height);
    report_ms("scene_ms", ms_between(t, now_ns()));
    t = now_ns();
    peer::LlvmpipeRenderer renderer(scene);  // context, buffers, textures, the framebuffer touched
    report_ms("context_ms", ms_between(t, now_ns()));
    peer::Image image;
    const peer::LlvmpipeTiming timing = renderer.render(args.scene, image, 1, 0);
    report_instant("first_pixel_ns", ns_of(timing.first_pixel));
    report_ms("compile_ms", timing.compile_ms);         // GLSL compile + link (no machine code yet)
    report_ms("first_draw_ms", timing.first_frame_ms);  // its LLVM compile happens here
    report_ms("second_frame_ms", timing.median_ms);
    int64_t covered = 0;
    for (size_t i = 0, n = size_t(image.width) * image.height; i < n; ++i) covered += image.covered(i);
    std::printf("covered %lld\n", (long long)covered);
    return 0;
}
