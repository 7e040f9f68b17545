// The peer-comparison sphere (docs/peer-scene.md) for smash's pipeline: the UV-sphere mesh, the
// camera and light, the paper's Phong vertex shader and an untextured Phong fragment shader.
// Shared by smash-render-sphere, bench/pipeline_throughput and the pipeline tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <smash/smash.hpp>

#include "shaders.hpp"

namespace smash::examples {

// Interleaved position(3), normal(3), uv(2) floats per vertex, and uint32 triangle indices, in
// docs/peer-scene.md's order (100,000 triangles for 201 stacks and 250 slices).
struct SphereMesh {
    std::vector<float> vertices;
    std::vector<uint32_t> indices;
    size_t vertex_count() const { return vertices.size() / 8; }
};

inline SphereMesh make_sphere(int stacks = 201, int slices = 250, float r = 0.75f) {
    SphereMesh m;
    const double pi = 3.14159265358979323846;
    for (int i = 0; i <= stacks; ++i)
        for (int j = 0; j <= slices; ++j) {
            const double theta = pi * i / stacks, phi = 2 * pi * j / slices;
            const float n[3] = {float(-std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                                float(-std::sin(theta) * std::cos(phi))};
            const float v[8] = {
                r * n[0], r * n[1], r * n[2], n[0], n[1], n[2], float(double(j) / slices), float(double(i) / stacks)};
            m.vertices.insert(m.vertices.end(), v, v + 8);
        }
    auto index = [&](int i, int j) { return uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
            if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
            if (i != stacks - 1) m.indices.insert(m.indices.end(), {d, b, c});
        }
    return m;
}

// The Phong fragment shader of section 5.2 without textures: kd and ks are constant attributes,
// the exponent is 40 and the cosine is clamped at 0 (docs/peer-scene.md's note).
inline SmShader phong_untextured_fragment_shader(const SmAttributeColor3f& kd, const SmAttributeColor3f& ks) {
    // clang-format off
    SmShader phong1 = SmBeginShader(1, "phong1_untextured"); {
        SmInputVector3f hv;      // half-vector (VCS)
        SmInputTexCoord2f u;     // texture coordinates: unused here, so never interpolated
        SmInputNormal3f nv;      // normal (VCS)
        SmInputColor3f ec;       // irradiance
        SmInputParam1f pdz;      // fragment depth (DCS)
        SmInputParam2us pdxy;    // fragment 2D position (DCS)

        SmOutputColor3f fc;      // final fragment color
        SmOutputParam1f fpdz;    // final fragment depth
        SmOutputParam2us fpdxy;  // final fragment 2D position

        SmRegParam1f c = max((normalize(hv) | normalize(nv)), 0);
        fc = (kd + ks * pow(c, 40)) * ec;
        fpdz = pdz;
        fpdxy = pdxy;
    } SmEndShader();
    // clang-format on
    return phong1;
}

// Attributes, shaders and mesh of the scene; bind() loads them into a context.
struct SphereScene {
    PhongAttributes attrs;
    // The mean colours of docs/peer-scene.md's kd checker and ks stripes.
    SmAttributeColor3f kd{"kd"}, ks{"ks"};
    SmShader vertex_shader, fragment_shader;
    SphereMesh mesh;

    explicit SphereScene(int stacks = 201, int slices = 250) : mesh(make_sphere(stacks, slices)) {
        kd = glm::vec3(218.0f, 140.0f, 110.0f) / 255.0f;
        ks = glm::vec3(140.0f, 140.0f, 140.0f) / 255.0f;
        attrs.modelview = glm::translate(glm::mat4(1), glm::vec3(0, 0, -3));
        attrs.light_color = glm::vec3(10, 10, 10);
        attrs.light_position = glm::vec3(2, 2, 2);
        vertex_shader = phong_vertex_shader(attrs);
        fragment_shader = phong_untextured_fragment_shader(kd, ks);
    }

    // GL state of the scene: depth test GL_LESS, culling off, clear to (0,0,0,0) and 1.
    void bind(pipeline::Context& ctx) {
        attrs.perspective =
            glm::perspective(glm::radians(45.0f), float(ctx.width()) / float(ctx.height()), 0.1f, 100.0f);
        ctx.bind(vertex_shader);
        ctx.bind(fragment_shader);
        ctx.depth_test(true);
        ctx.depth_func(pipeline::DepthFunc::Less);
        ctx.cull(pipeline::CullMode::None);
        ctx.clear_color(0, 0, 0, 0);
        ctx.clear_depth(1);
        // phong0's inputs: ui (uv), nm (normal), pm (position), read from the interleaved array.
        const size_t stride = 8 * sizeof(float);
        const size_t n = mesh.vertices.size() / 8;  // vertices: draws are checked against it
        ctx.param_pointer(0, 2, stride, mesh.vertices.data() + 6, n);
        ctx.param_pointer(1, 3, stride, mesh.vertices.data() + 3, n);
        ctx.param_pointer(2, 3, stride, mesh.vertices.data(), n);
    }

    // One frame: clear, one indexed draw, finish.
    void frame(pipeline::Context& ctx) {
        ctx.clear(true, true);
        ctx.draw_elements(pipeline::Primitive::Triangles, int(mesh.indices.size()), mesh.indices.data());
        ctx.finish();
    }
};

}  // namespace smash::examples
