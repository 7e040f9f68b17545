// startup_child_smash: one process start to first pixel with smash, for the startup parent. Draws
// the PEER_SCENE frame once (SmashRenderer, the code bench/peer times) and reports each part of
// the way there; the kernel cache and tier come from the environment the parent sets
// (SMASH_CACHE_DIR, SMASH_JIT_OPT). --shader-files draws with shaders read from files instead of
// captured ones (--save-shaders writes them). With --compile, times jit::compile per shader and tier.
#include <smash/smash.hpp>

#include "child_args.hpp"
#include "report.hpp"
#include "smash_peer.hpp"

using namespace smash;
using namespace smash::startup;

namespace {

// Each shader's compile in each tier, cache off; the process's first compile (which also starts
// the JIT: ORC session, target, SLEEF symbols) is reported apart.
void time_compiles() {
    jit::CacheOptions off = jit::cache_options();
    off.enabled = false;
    jit::set_cache_options(off);
    const peer::PeerScene scene = peer::make_peer_scene(64, 64);
    peer::SmashRenderer renderer(scene);
    const auto [vs, phong] = renderer.capture(peer::Shading::phong);
    const SmShader marble = renderer.capture(peer::Shading::marble).second;
    const int64_t t0 = now_ns();
    const auto first = jit::compile(vs.specialized_program(), {0, jit::Optimization::Quick});
    report_ms("first_compile_wall_ms", ms_between(t0, now_ns()));
    report_ms("first_compile_ms", first->compile_ms);
    const struct {
        const char* name;
        const SmShader& shader;
    } shaders[] = {{"vertex", vs}, {"phong", phong}, {"marble", marble}};
    for (jit::Optimization o : {jit::Optimization::Interpret, jit::Optimization::Quick, jit::Optimization::Full})
        for (const auto& s : shaders) {
            jit::forget_process_kernels();  // else the kernel kept in the process is returned
            const auto k = jit::compile(s.shader.specialized_program(), {0, o});  // what compile() compiles
            std::printf("compile_%s_%s_ms %.4f\n", jit::to_string(o), s.name, k->compile_ms);
        }
}

}  // namespace

int main(int argc, char** argv) {
    const int64_t main_ns = now_ns();
    const ChildArgs args = parse_child_args(argc, argv);
    report_process_start(main_ns);
    if (args.compile) {
        time_compiles();
        return 0;
    }
    int64_t t = now_ns();
    const peer::PeerScene scene = peer::make_peer_scene(args.width, args.height);
    report_ms("scene_ms", ms_between(t, now_ns()));
    t = now_ns();
    peer::SmashRenderer renderer(scene);  // uploads the textures; smash builds their MIP chains
    report_ms("textures_ms", ms_between(t, now_ns()));
    peer::Image image;
    if (!args.save_shaders.empty()) {
        // Drawn once first, and the Full kernels waited for: the files carry them.
        const std::pair<SmShader, SmShader> shaders = renderer.capture(args.scene);
        renderer.render(shaders, args.threads, false, image, 1, 0);
        jit::wait_for_background_compiles();
        shaders.first.save(shader_file(args.save_shaders, args.scene, "vs"));
        shaders.second.save(shader_file(args.save_shaders, args.scene, "fs"));
        return 0;
    }
    // One frame after the first: its time is the first frame's without the first-use costs.
    peer::SmashTiming timing;
    if (args.shader_files.empty()) {
        timing = renderer.render(args.scene, args.threads, false, image, 1, 0);
    } else {
        t = now_ns();
        std::pair<SmShader, SmShader> shaders{SmShader::load(shader_file(args.shader_files, args.scene, "vs")),
                                              SmShader::load(shader_file(args.shader_files, args.scene, "fs"))};
        const double load_ms = ms_between(t, now_ns());
        timing = renderer.render(std::move(shaders), args.threads, false, image, 1, 0);
        timing.capture_ms = load_ms;  // reading the files takes the capture's place
    }
    const jit::CacheStats cache = jit::cache_stats();
    report_instant("first_pixel_ns", ns_of(timing.first_pixel));
    report_ms("capture_ms", timing.capture_ms);
    report_ms("context_ms", timing.context_ms);
    report_ms("first_draw_ms", timing.first_draw_ms);
    report_ms("compile_ms", cache.compile_ms);  // the compiles the first draw waited for, summed
    report_ms("wait_ms", cache.wait_ms);        // the wall time it waited for them and the loads
    report_ms("cache_load_ms", cache.load_ms);
    report_ms("second_frame_ms", timing.median_ms);
    std::printf("first_draw_faults %ld\nsecond_frame_faults %ld\n", timing.first_draw_faults,
                timing.second_frame_faults);
    std::printf("kernels_compiled %zu\nkernels_loaded %zu\n", cache.misses, cache.disk_hits);
    int64_t covered = 0;
    for (size_t i = 0, n = size_t(image.width) * image.height; i < n; ++i) covered += image.covered(i);
    std::printf("covered %lld\n", (long long)covered);
    if (args.wait_background) jit::wait_for_background_compiles();
    return 0;
}
