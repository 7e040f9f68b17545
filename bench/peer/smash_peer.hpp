// smash's side of the peer comparison (docs/peer-scene.md): the scene's vertex shader and its phong and
// marble fragment shaders written in smash's DSL, drawn through smash::pipeline::Context with
// vertex arrays, timed per frame. Also a PFM reader for images another renderer dumped.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include <smash/frontend/shader.hpp>
#include <smash/pipeline/stats.hpp>

#include "image.hpp"
#include "peer_scene.hpp"

namespace smash::peer {

struct SmashTiming {
    double median_ms = 0, min_ms = 0, total_ms = 0;  // total: the timed frames' sum
    // The median of the frames' process CPU time (every thread's; CLOCK_PROCESS_CPUTIME_ID): on a
    // shared machine steadier than the wall time, which waits while other programs run.
    double median_cpu_ms = 0;
    double first_frame_ms = 0;  // shader capture + context + compile (bind) + the first frame
    // Its parts (bench/startup): capture, context (made, shaders bound, state set), first draw
    // (clear + draw + finish: links and compiles the kernels), and when its finish returned.
    double capture_ms = 0, context_ms = 0, first_draw_ms = 0;
    long first_draw_faults = 0, second_frame_faults = 0;  // minor page faults (getrusage) in each
    std::chrono::steady_clock::time_point first_pixel;
    int frames = 0;
    // Counters of one frame (the last timed one).
    int64_t fragments_covered = 0, fragments_early_z_rejected = 0, fragments_overdrawn = 0, fragments_shaded = 0,
            lanes_shaded = 0, fragments_written = 0, fragments_depth_failed = 0, triangles_in = 0;
    std::string stats;            // every counter (pipeline::to_string)
    pipeline::PhaseTimes phases;  // the timed frames' draws and resolves, by phase (summed)
};

class SmashRenderer {
public:
    // Makes the textures (the scene's level-0 texels; smash builds the MIP chains). The scene must
    // outlive the renderer.
    explicit SmashRenderer(const PeerScene& scene);
    ~SmashRenderer();

    // Captures the shaders afresh (tier: fast = smash::ir::Tier::Fast on both), makes a context
    // with `threads` threads, renders 1 + warmup + frames frames; `out` is the last frame.
    SmashTiming render(Shading which, int threads, bool fast, Image& out, int frames, int warmup);

    // The vertex shader and `which` fragment shader as render() captures them, and render() with
    // given ones (captured, or read from shader files): bench/startup.
    std::pair<SmShader, SmShader> capture(Shading which);
    SmashTiming render(std::pair<SmShader, SmShader> shaders, int threads, bool fast, Image& out, int frames,
                       int warmup);

    // Samples per pixel of the contexts render() makes (ContextOptions::samples: 1, 4 or 8).
    void set_samples(int samples) { samples_ = samples; }
    // ContextOptions::front_first of the contexts render() makes (default on, as a user gets it).
    void set_front_first(bool on) { front_first_ = on; }

    // Compares smash's MIP chains (kd, ks) with the scene's, level by level; empty when equal,
    // else a description of the first difference.
    std::string check_mip_chains() const;

private:
    struct Impl;
    const PeerScene& scene_;
    std::unique_ptr<Impl> impl_;
    int samples_ = 1;
    bool front_first_ = true;
};

// Reads a little-endian or big-endian colour ("PF") or grey ("Pf") PFM; alpha is set to 1 for
// every pixel (PFM has no alpha). Throws on failure.
Image read_pfm(const std::string& path);

}  // namespace smash::peer
