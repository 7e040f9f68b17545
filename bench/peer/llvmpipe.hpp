// The peer scene rendered by Mesa's llvmpipe through OSMesa (GL 3.3 core, the GLSL of
// docs/peer-scene.md), timed per frame. Built only where OSMesa is installed.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "image.hpp"
#include "peer_scene.hpp"

namespace smash::peer {

struct LlvmpipeTiming {
    double compile_ms = 0;      // glCompileShader + glLinkProgram (GLSL to NIR; no machine code yet)
    double first_frame_ms = 0;  // the first frame with the program: llvmpipe JIT-compiles its shaders here
    std::chrono::steady_clock::time_point first_pixel;  // when that frame's glFinish returned (bench/startup)
    double median_ms = 0;                               // of the timed frames, each clear + draw + glFinish
    double min_ms = 0;
    int frames = 0;
    int64_t samples_passed = 0;  // GL_SAMPLES_PASSED over one frame
};

// One OSMesa context with a 1920x1080 (scene-sized) FBO: GL_RGBA32F colour and
// GL_DEPTH_COMPONENT32F depth, the mesh in buffer objects and the scene's textures with all
// their mip levels. llvmpipe sizes its thread pool from LP_NUM_THREADS when the process creates
// its first context (OSMesa makes one gallium screen per process), so a different thread count
// needs a fresh process.
class LlvmpipeRenderer {
public:
    // Throws std::runtime_error when no core-profile context or complete FBO can be made. The
    // scene must outlive the renderer; only one renderer may be current per thread.
    // samples > 1: the FBO is multisampled (glRenderbufferStorageMultisample) and each frame is
    // resolved into a single-sample one by glBlitFramebuffer, inside the timed frame.
    explicit LlvmpipeRenderer(const PeerScene& scene, int samples = 1);
    ~LlvmpipeRenderer();
    LlvmpipeRenderer(const LlvmpipeRenderer&) = delete;
    LlvmpipeRenderer& operator=(const LlvmpipeRenderer&) = delete;

    std::string renderer() const;  // GL_RENDERER and GL_VERSION
    // llvmpipe's rasteriser threads in this process (threads named llvmpipe-N; Linux only), to
    // confirm that LP_NUM_THREADS took effect.
    int rasteriser_threads() const;

    // Compiles the program on its first use (then reports that compile and first frame), renders
    // `warmup` untimed frames (one with the samples-passed query) and `frames` timed ones, and
    // reads the last frame back into `out` (kept allocated across calls).
    LlvmpipeTiming render(Shading which, Image& out, int frames = 20, int warmup = 3);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace smash::peer
