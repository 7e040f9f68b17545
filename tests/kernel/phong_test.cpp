// The paper's Phong vertex shader (section 5.1) through the whole core: capture, golden IR dumps
// before and after optimisation, and the JIT kernel against the interpreter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include <smash/ir/ir.hpp>

#include "shaders.hpp"

using namespace smash;

namespace {

// Compares `text` with tests/golden/<name>; SMASH_UPDATE_GOLDEN=1 rewrites the file instead.
void expect_golden(const std::string& name, const std::string& text) {
    const std::string path = std::string(SMASH_GOLDEN_DIR) + "/" + name;
    if (std::getenv("SMASH_UPDATE_GOLDEN")) {
        std::ofstream(path) << text;
        return;
    }
    std::ifstream f(path);
    ASSERT_TRUE(f) << "missing golden file " << path << " (run with SMASH_UPDATE_GOLDEN=1 to create it)";
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_EQ(ss.str(), text) << "IR differs from " << path
                              << "; if the change is intended, rerun with SMASH_UPDATE_GOLDEN=1";
}

struct Scene {
    examples::PhongAttributes attrs;
    Scene() {
        attrs.modelview = glm::translate(glm::mat4(1), glm::vec3(0.25f, -0.5f, -3.0f)) *
                          glm::rotate(glm::mat4(1), 0.7f, glm::normalize(glm::vec3(1, 2, 0.5f))) *
                          glm::scale(glm::mat4(1), glm::vec3(1.5f, 0.75f, 1.0f));
        attrs.perspective = glm::perspective(glm::radians(45.0f), 16.0f / 9.0f, 0.1f, 100.0f);
        attrs.light_color = glm::vec3(10, 10, 10);
        attrs.light_position = glm::vec3(2, 2, 2);
    }
};

}  // namespace

TEST(PhongVertexShader, CapturesTheLayoutInDeclarationOrder) {
    Scene s;
    SmShader phong0 = examples::phong_vertex_shader(s.attrs);
    const ir::Program& p = phong0.program();
    ASSERT_EQ(p.inputs.size(), 3u);
    EXPECT_EQ(p.inputs[0].width, 2);  // ui
    EXPECT_EQ(p.inputs[1].semantic, ir::Semantic::Normal);
    EXPECT_EQ(p.inputs[2].word, 5);  // pm after ui (2) and nm (3)
    ASSERT_EQ(p.outputs.size(), 5u);
    EXPECT_EQ(p.outputs.back().semantic, ir::Semantic::Point);  // pd, last: the rasterizer's position
    EXPECT_EQ(p.outputs.back().width, 4);
    EXPECT_EQ(p.output_words(), 15);
    // modelview plain and inverse-transposed (for the normal), perspective, two light attributes.
    EXPECT_EQ(p.uniforms.size(), 5u);
}

TEST(PhongVertexShader, GoldenIrBeforeAndAfterOptimisation) {
    Scene s;
    SmShader phong0 = examples::phong_vertex_shader(s.attrs);
    expect_golden("phong0.captured.ir", ir::print(phong0.captured()));
    expect_golden("phong0.optimized.ir", phong0.dump());
    EXPECT_LT(phong0.program().insts.size(), phong0.captured().insts.size());
}

TEST(PhongVertexShader, KernelMatchesInterpreterAtEveryWidth) {
    Scene s;
    SmShader phong0 = examples::phong_vertex_shader(s.attrs);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const int n = 1001;
    for (int width : {4, 8, 16}) {
        if (!jit::width_supported(width)) continue;
        for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
            phong0.set_tier(tier);
            ShaderKernel k = phong0.compile({width});
            const UniformSnapshot uniforms = k.uniforms();
            std::vector<uint32_t> in(n * k.input_words()), out(n * k.output_words());
            for (int v = 0; v < n; ++v) {
                glm::vec3 nrm = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
                float packet[8] = {0.5f + 0.5f * u(rng), 0.5f + 0.5f * u(rng), nrm.x,        nrm.y, nrm.z,
                                   0.75f * nrm.x,        0.75f * nrm.y,        0.75f * nrm.z};
                std::memcpy(&in[v * 8], packet, sizeof packet);
            }
            k.run_packets(in.data(), out.data(), n, uniforms.data());
            ir::Interpreter oracle(phong0.program());
            const size_t outputs = phong0.program().outputs.size();
            std::vector<double> ref(oracle.output_components());
            // Whole-shader bound: every output is a short chain of ops meeting docs/precision.md, so
            // its error stays within 2^-17 (accurate) of the output's range over the batch (the
            // largest |component| seen). Per packet, cancellation (a dot product near 0 at
            // grazing light) makes relative error meaningless, hence the range.
            std::vector<double> range(outputs, 0), error(outputs, 0);
            for (int v = 0; v < n; ++v) {
                oracle.run(&in[v * 8], uniforms.data(), ref.data());
                for (size_t o = 0; o < outputs; ++o) {
                    const ir::Slot& slot = phong0.program().outputs[o];
                    const int c0 = oracle.component_offset(static_cast<int>(o));
                    for (int c = 0; c < slot.width; ++c) {
                        float got;
                        std::memcpy(&got, &out[v * 15 + slot.word + c], 4);
                        ASSERT_TRUE(std::isfinite(got));
                        range[o] = std::max(range[o], std::abs(ref[c0 + c]));
                        error[o] = std::max(error[o], std::abs(got - ref[c0 + c]));
                    }
                }
            }
            double worst = 0;
            for (size_t o = 0; o < outputs; ++o) worst = std::max(worst, error[o] / range[o]);
            EXPECT_LT(worst, tier == ir::Tier::Accurate ? 0x1p-17 : 0x1p-15) << "width " << width;
        }
    }
}
