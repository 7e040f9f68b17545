// Hand-written C++ versions of the paper's Phong vertex shader (examples/shaders.hpp), the
// baselines kernel_throughput measures the JIT against. Not part of the library.
#pragma once

#include <cstddef>

#include <glm/glm.hpp>

namespace smash::bench {

// The shader's attributes as a C++ programmer holds them.
struct PhongScene {
    glm::mat4 modelview{1.0f};  // affine
    glm::mat4 perspective{1.0f};
    glm::vec3 light_position{0.0f};  // VCS
    glm::vec3 light_color{0.0f};
};

// One vertex in and out, in the shader's declaration order. GLM's vectors are tightly packed
// floats, so these are exactly the paper's packets (8 and 15 words).
struct PhongVertexIn {
    glm::vec2 uv;
    glm::vec3 normal;
    glm::vec3 position;
};
struct PhongVertexOut {
    glm::vec3 hv;
    glm::vec2 uv;
    glm::vec3 nv;
    glm::vec3 ec;
    glm::vec4 pd;
};
static_assert(sizeof(PhongVertexIn) == 8 * sizeof(float) && sizeof(PhongVertexOut) == 15 * sizeof(float));

// Scalar GLM, one AoS vertex at a time, written the obvious way (glm::normalize, mat4 * vec4).
void phong_glm(const PhongScene& scene, const PhongVertexIn* in, PhongVertexOut* out, size_t n);

// Structure of arrays, one float array per packet word (in[8], out[15], the kernel ABI's layout),
// per-component arithmetic on restrict-qualified pointers so that the compiler vectorises it.
void phong_soa(const PhongScene& scene, const float* const* in, float* const* out, size_t n);

}  // namespace smash::bench
