#include "phong.hpp"

namespace smash::examples {

PhongScene::PhongScene(ir::Tier tier) {
    const int n = texture_size;
    kd_texels.resize(size_t(n) * n * 3);
    ks_texels.resize(size_t(n) * n * 3);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const size_t i = 3 * (size_t(y) * n + x);
            const bool light = ((x >> 5) ^ (y >> 5)) & 1;
            kd_texels[i + 0] = light ? 232 : 204, kd_texels[i + 1] = light ? 216 : 64;
            kd_texels[i + 2] = light ? 180 : 40;
            const uint8_t g = ((x >> 3) & 1) ? 40 : 240;
            ks_texels[i + 0] = ks_texels[i + 1] = ks_texels[i + 2] = g;
        }
    material.phong_kd.load(kd_texels.data(), n, n);
    material.phong_ks.load(ks_texels.data(), n, n);
    material.phong_exp = exponent;
    material.phong_exp.constant(true);  // fixed: kernels take pow(x, n) by repeated squaring
    vertex_shader = phong_vertex_shader(attrs);
    fragment_shader = phong_fragment_shader(material);
    set_tier(tier);
}

void PhongScene::bind(pipeline::Context& ctx) {
    bind_state(ctx);
    // phong0's inputs: ui (uv), nm (normal), pm (position), from the interleaved array.
    const size_t stride = 8 * sizeof(float);
    const size_t n = mesh.vertices.size() / 8;  // vertices: draws are checked against it
    ctx.param_pointer(0, 2, stride, mesh.vertices.data() + 6, n);
    ctx.param_pointer(1, 3, stride, mesh.vertices.data() + 3, n);
    ctx.param_pointer(2, 3, stride, mesh.vertices.data(), n);
}

std::string PhongScene::description() const {
    return "scene=phong sphere=201x250 r=0.75 vertex=phong0 fragment=phong1 kd=checker32 ks=stripes8 exp=40";
}

std::unique_ptr<Scene> make_phong_scene(ir::Tier tier) { return std::make_unique<PhongScene>(tier); }

}  // namespace smash::examples
