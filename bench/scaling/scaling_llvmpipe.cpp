// scaling_llvmpipe: one bench/scaling point drawn by Mesa's llvmpipe (bench/peer's LlvmpipeRenderer)
// in a process of its own, as the scaling parent runs it: llvmpipe brings its own LLVM and reads
// LP_NUM_THREADS once per process (the parent sets it, GLIBC_TUNABLES and
// MESA_SHADER_CACHE_DISABLE). Prints one line: "llvmpipe ms_median ms_min frames samples_passed
// faults_per_frame peak_rss_mb rasteriser_threads".
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "llvmpipe.hpp"
#include "peer_cli.hpp"

using namespace smash;

namespace {

long minor_faults() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

}  // namespace

int main(int argc, char** argv) try {
    int width = 1920, height = 1080, stacks = 201, slices = 250, frames = 10, warmup = 2;
    CLI::App app("One bench/scaling point (the phong sphere) drawn by llvmpipe; run by scaling.", "scaling_llvmpipe");
    app.add_option("--width", width)->check(CLI::Range(16, 16384))->required();
    app.add_option("--height", height)->check(CLI::Range(16, 16384))->required();
    app.add_option("--stacks", stacks)->check(CLI::Range(2, 1 << 16))->required();
    app.add_option("--slices", slices)->check(CLI::Range(3, 1 << 16))->required();
    peer::add_frames(app, frames, 1, warmup, 1);
    peer::parse_or_exit(app, argc, argv);

    const peer::PeerScene scene = peer::make_peer_scene(width, height, stacks, slices);
    peer::LlvmpipeRenderer gl(scene);
    peer::Image image;
    // The program's build and first frame, then the warm-up (and the samples-passed query)...
    const peer::LlvmpipeTiming first = gl.render(peer::Shading::phong, image, 1, warmup);
    // ...then the timed frames (after one more untimed frame, which the faults' count shares).
    const long f0 = minor_faults();
    const peer::LlvmpipeTiming t = gl.render(peer::Shading::phong, image, frames, 1);
    const double faults = double(minor_faults() - f0) / (frames + 1);
    // This process's peak RSS (VmHWM: ru_maxrss would carry the parent's peak over the spawn).
    double peak_mb = 0;
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmHWM:", 0) == 0) peak_mb = std::atof(line.c_str() + 6) / 1024;
    std::printf("llvmpipe %.4f %.4f %d %lld %.1f %.1f %d\n", t.median_ms, t.min_ms, t.frames,
                (long long)first.samples_passed, faults, peak_mb, gl.rasteriser_threads());
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "scaling_llvmpipe: %s\n", e.what());
    return 1;
}
