#include "marble.hpp"

#include <algorithm>
#include <cmath>

namespace smash::examples {

namespace {
uint8_t quantise(double v) { return uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); }
}  // namespace

MarbleScene::MarbleScene(ir::Tier tier) {
    quadric[0][0] = 1.0f, quadric[1][1] = 0.5f, quadric[2][2] = 0.25f;
    quadric[0][1] = quadric[1][0] = 0.4f;
    quadric[1][2] = quadric[2][1] = 0.2f;
    params.quadric_coefficients = quadric;
    for (int i = 0; i < octaves; ++i) params.pnm_alpha[i] = std::ldexp(1.0f, -i);  // 0.5^i
    cd_texels.resize(table_size * 3);
    cs_texels.resize(table_size * 3);
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < table_size; ++i) {
        const double t = (i + 0.5) / table_size, v = 0.5 + 0.5 * std::sin(2 * pi * t);
        cd_texels[3 * i + 0] = quantise(0.25 + 0.70 * v);
        cd_texels[3 * i + 1] = quantise(0.22 + 0.66 * v);
        cd_texels[3 * i + 2] = quantise(0.30 + 0.58 * v);
        cs_texels[3 * i + 0] = cs_texels[3 * i + 1] = cs_texels[3 * i + 2] = quantise(0.10 + 0.60 * v);
    }
    params.pnm_cd.load(cd_texels.data(), table_size);
    params.pnm_cs.load(cs_texels.data(), table_size);
    params.phong_exp = exponent;
    vertex_shader = marble_vertex_shader(attrs, params);
    fragment_shader = marble_fragment_shader(params);
    set_tier(tier);
}

void MarbleScene::bind(pipeline::Context& ctx) {
    bind_state(ctx);
    // pnm0's inputs: nm (normal), pm (position).
    const size_t stride = 8 * sizeof(float);
    ctx.param_pointer(0, 3, stride, mesh.vertices.data() + 3);
    ctx.param_pointer(1, 3, stride, mesh.vertices.data());
}

std::string MarbleScene::description() const {
    return "scene=marble sphere=201x250 r=0.75 vertex=pnm0 fragment=pnm1 A=[[1,.4,0],[.4,.5,.2],[0,.2,.25]] "
           "octaves=4 exp=40";
}

std::unique_ptr<Scene> make_marble_scene(ir::Tier tier) { return std::make_unique<MarbleScene>(tier); }

}  // namespace smash::examples
