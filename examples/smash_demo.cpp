// smash-demo: captures the paper's Phong vertex shader, prints its IR, JIT-compiles it and
// measures its throughput, through the public API alone. (The pipeline's EXR renders come with
// smash-render; bench/kernel_throughput compares the kernel with the interpreter and GLM loops.)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "shaders.hpp"

using namespace smash;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main() try {
    examples::PhongAttributes attrs;
    attrs.modelview = glm::translate(glm::mat4(1), glm::vec3(0, 0, -3));
    attrs.perspective = glm::perspective(glm::radians(45.0f), 1920.0f / 1080.0f, 0.1f, 100.0f);
    attrs.light_color = glm::vec3(10, 10, 10);
    attrs.light_position = glm::vec3(2, 2, 2);

    SmShader phong0 = examples::phong_vertex_shader(attrs);
    std::printf("%s\n", phong0.dump().c_str());
    std::printf("captured %zu instructions, %zu after optimisation\n", phong0.captured().insts.size(),
                phong0.program().insts.size());

    ShaderKernel kernel = phong0.compile();
    std::printf("JIT: %d lanes per step on %s, compiled in %.1f ms\n", kernel.width(), host_cpu().c_str(),
                kernel.compile_ms());

    // A UV sphere's worth of vertices, in SoA arrays: uv (2), normal (3), position (3).
    const size_t n = 50702;
    std::vector<std::vector<float>> in(kernel.input_words(), std::vector<float>(n));
    std::vector<std::vector<float>> out(kernel.output_words(), std::vector<float>(n));
    for (size_t v = 0; v < n; ++v) {
        const double theta = M_PI * (v % 202) / 201.0, phi = 2 * M_PI * (v / 202) / 251.0;
        const float nrm[3] = {float(-std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                              float(-std::sin(theta) * std::cos(phi))};
        const float word[8] = {float(v % 202) / 201.0f, float(v / 202) / 251.0f, nrm[0],        nrm[1], nrm[2],
                               0.75f * nrm[0],          0.75f * nrm[1],          0.75f * nrm[2]};
        for (int k = 0; k < 8; ++k) in[k][v] = word[k];
    }
    std::vector<const float*> in_ptrs;
    std::vector<float*> out_ptrs;
    for (auto& a : in) in_ptrs.push_back(a.data());
    for (auto& a : out) out_ptrs.push_back(a.data());
    const UniformSnapshot uniforms = kernel.uniforms();

    kernel.run(in_ptrs.data(), out_ptrs.data(), n, uniforms.data());  // warm-up
    const int reps = 50;
    auto t = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) kernel.run(in_ptrs.data(), out_ptrs.data(), n, uniforms.data());
    const double jit_rate = reps * n / seconds_since(t);
    std::printf("throughput: JIT %.1f M vertices/s, one thread\n", jit_rate / 1e6);
    return 0;
} catch (const Error& e) {
    std::fprintf(stderr, "smash-demo: %s\n", e.what());
    return 1;
}
