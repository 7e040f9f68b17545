// Roofline: per kernel, the floating-point work per packet counted from its IR, the achieved
// GFLOP/s on one thread, and the fraction of the machine's peak, measured here with an FMA loop
// in the same run. Counted: IEEE basic ops per component, as the op table's flops column gives them
// (add, sub, mul, div, sqrt, min/max, comparisons, ddx/ddy; dot n + n - 1, cross 9, normalize and
// length as their arithmetic). Library functions (the transcendental flag: sin, exp, pow, ...),
// texture lookups and noise evaluations (value or gradient, octaves included) are listed apart, not
// counted as FLOPs, so kernels heavy in them read below the roof by construction.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <smash/ir/ir.hpp>

#include "shaders.hpp"

using namespace smash;
using Clock = std::chrono::steady_clock;

namespace {

struct Work {
    double flops = 0, calls = 0, lookups = 0, noises = 0;
};

// Everything from the op table (ir/op.hpp): its flops column, and its flags for what is listed
// apart, so that a new op is counted as it is declared.
Work count(const ir::Program& p) {
    Work w;
    for (const ir::Inst& i : p.insts) {
        const int n = i.type.width;
        const int a = i.nargs ? p.insts[i.args[0]].type.width : 0;
        w.flops += ir::op_flops(i.op, n, a);
        if (ir::op_is_transcendental(i.op)) w.calls += n;
        if (i.op == ir::Op::Sample) w.lookups += 1;
        if (ir::op_has(i.op, ir::OpFlag::noise)) w.noises += 1;
    }
    return w;
}

// The peak: 16 independent FMA chains on <16 x float> (the host's widest vectors), 2 FLOPs per
// lane per FMA.
double peak_gflops() {
    constexpr int chains = 16, lanes = 16;
    float acc[chains][lanes];
    for (int c = 0; c < chains; ++c)
        for (int l = 0; l < lanes; ++l) acc[c][l] = 1.0f + 1e-3f * (c + l);
    const float m = 0.999999f, add = 1e-7f;
    const long iterations = 20'000'000;
    const auto t0 = Clock::now();
    for (long it = 0; it < iterations; ++it)
        for (int c = 0; c < chains; ++c)
#pragma GCC ivdep
            for (int l = 0; l < lanes; ++l) acc[c][l] = std::fma(acc[c][l], m, add);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    float sink = 0;
    for (auto& row : acc)
        for (float v : row) sink += v;
    if (sink == 42) std::printf(" ");
    return 2.0 * chains * lanes * iterations / s / 1e9;
}

struct Case {
    std::string name;
    SmShader shader;
};

double ns_per_lane(const SmShader& s) {
    ShaderKernel k = s.compile();
    const size_t n = 1 << 14;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> d(-1, 1);
    std::vector<std::vector<float>> in(k.input_words(), std::vector<float>(n)),
        out(k.output_words(), std::vector<float>(n));
    for (auto& a : in)
        for (float& x : a) x = d(rng);
    std::vector<const float*> ip;
    std::vector<float*> op;
    for (auto& a : in) ip.push_back(a.data());
    for (auto& a : out) op.push_back(a.data());
    const UniformSnapshot u = k.uniforms();
    std::vector<double> times;
    for (int r = 0; r < 31; ++r) {
        const auto t0 = Clock::now();
        for (int rep = 0; rep < 4; ++rep) k.run(ip.data(), op.data(), n, u.data());
        times.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / (4.0 * n));
    }
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
}

}  // namespace

int main() {
    examples::PhongAttributes a;
    a.modelview = glm::translate(glm::mat4(1), glm::vec3(0, 0, -3));
    a.perspective = glm::perspective(glm::radians(45.0f), 16.0f / 9.0f, 0.1f, 100.0f);
    a.light_color = glm::vec3(10);
    a.light_position = glm::vec3(2);
    examples::PhongMaterial pm;
    std::vector<float> texels(256 * 256 * 3, 0.5f);
    pm.phong_kd.load(texels.data(), 256, 256);
    pm.phong_ks.load(texels.data(), 256, 256);
    pm.phong_exp = 40.0f;
    examples::MarbleParameters mp;
    for (int i = 0; i < 4; ++i) mp.pnm_alpha[i] = std::pow(0.5f, i);
    std::vector<float> table(256 * 3, 0.5f);
    mp.pnm_cd.load(table.data(), 256);
    mp.pnm_cs.load(table.data(), 256);
    mp.phong_exp = 40.0f;

    std::vector<Case> cases = {{"phong vertex (5.1)", examples::phong_vertex_shader(a)},
                               {"phong fragment (5.2)", examples::phong_fragment_shader(pm)},
                               {"marble vertex (7.1)", examples::marble_vertex_shader(a, mp)},
                               {"marble fragment (7.2)", examples::marble_fragment_shader(mp)}};
    const double peak = peak_gflops();
    std::printf("roofline, one thread, %s, %d lanes per step; peak %.1f GFLOP/s (FMA loop, this run)\n",
                jit::host_cpu().c_str(), jit::host_width(), peak);
    std::printf("%-24s %6s %7s %7s %7s %9s %9s %8s\n", "kernel", "FLOPs", "calls", "lookups", "noise", "ns/lane",
                "GFLOP/s", "of peak");
    for (const ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
        std::printf("-- %s tier\n", ir::to_string(tier));
        for (Case& c : cases) {
            c.shader.set_tier(tier);
            const Work w = count(c.shader.program());
            const double ns = ns_per_lane(c.shader);
            const double gflops = w.flops / ns;
            std::printf("%-24s %6.0f %7.0f %7.0f %7.0f %9.3f %9.2f %7.1f%%\n", c.name.c_str(), w.flops, w.calls,
                        w.lookups, w.noises, ns, gflops, 100 * gflops / peak);
        }
    }
    return 0;
}
