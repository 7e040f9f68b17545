// The peer scene rendered through Vulkan by a CPU driver (SwiftShader or Mesa's lavapipe, whichever
// ICD the loader was pointed at), headless, timed per frame. Built only where the Vulkan headers,
// loader and glslangValidator are installed.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "image.hpp"
#include "peer_scene.hpp"

namespace smash::peer {

struct VulkanTiming {
    double compile_ms = 0;      // SPIR-V read + vkCreateShaderModule + vkCreateGraphicsPipelines
    double first_frame_ms = 0;  // the first frame with the pipeline (a driver may JIT-compile there)
    double median_ms = 0;       // of the timed frames, each vkQueueSubmit (clear + draw) + vkWaitForFences
    double min_ms = 0;
    int frames = 0;
    int64_t samples_passed = -1;  // a precise occlusion query over one frame; -1: the device has none
};

// No Vulkan driver to run on: the loader found no ICD, or the ICD offers no physical device. The
// callers skip the peer on this one, and fail on any other error.
struct VulkanUnavailable : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// One VkDevice with a scene-sized (1920x1080) R32G32B32A32_SFLOAT colour and D32_SFLOAT depth
// attachment, the mesh in buffers, the scene's textures with all their mip levels, and one
// pipeline per shading, made on first use from the SPIR-V files peer.vert.spv, phong.frag.spv and
// marble.frag.spv in `spirv_dir` (bench/peer/vulkan/*.glsl compiled at build time). The frame
// lies row for row as GL's: Vulkan's framebuffer y = 0 is GL's window y = 0 with the same
// projection, so `Image` row 0 is framebuffer row 0.
class VulkanRenderer {
public:
    // Throws VulkanUnavailable without an ICD or device, std::runtime_error on any other failure.
    // The scene must outlive the renderer.
    VulkanRenderer(const PeerScene& scene, std::string spirv_dir);
    ~VulkanRenderer();
    VulkanRenderer(const VulkanRenderer&) = delete;
    VulkanRenderer& operator=(const VulkanRenderer&) = delete;

    std::string renderer() const;  // the device name, driver and API versions
    int subpixel_bits() const;     // VkPhysicalDeviceLimits::subPixelPrecisionBits

    // Builds the pipeline on its first use (then reports that compile and first frame), renders
    // `warmup` untimed frames (one with the occlusion query, where the device has precise ones) and
    // `frames` timed ones, and copies the last frame back into `out`.
    VulkanTiming render(Shading which, Image& out, int frames = 20, int warmup = 3);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace smash::peer
