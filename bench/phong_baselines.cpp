#include "phong_baselines.hpp"

#include <algorithm>
#include <cmath>

namespace smash::bench {

// Compiled in its own translation unit (with -O3 -march=native, and -fno-math-errno so that
// sqrt can be vectorised; the JIT's kernels do not set errno either) so that neither loop is
// specialised for the benchmark's data.

void phong_glm(const PhongScene& scene, const PhongVertexIn* in, PhongVertexOut* out, size_t n) {
    const glm::mat4& modelview = scene.modelview;
    const glm::mat4& perspective = scene.perspective;
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(modelview)));
    for (size_t i = 0; i < n; ++i) {
        const PhongVertexIn& v = in[i];
        PhongVertexOut& o = out[i];
        const glm::vec3 pv = glm::vec3(modelview * glm::vec4(v.position, 1.0f));
        o.pd = perspective * glm::vec4(pv, 1.0f);
        o.nv = glm::normalize(normal_matrix * v.normal);
        glm::vec3 lvv = scene.light_position - pv;
        const float rsq = 1.0f / glm::dot(lvv, lvv);
        lvv *= std::sqrt(rsq);
        const float ct = std::max(0.0f, glm::dot(o.nv, lvv));
        o.ec = scene.light_color * rsq * ct;
        const glm::vec3 vv = -glm::normalize(pv);
        o.hv = glm::normalize(lvv + vv);
        o.uv = v.uv;
    }
}

namespace {

// The uniforms as plain scalars: the loop keeps them in registers (broadcast once).
struct SoAScene {
    float m[3][4];   // modelview rows (affine)
    float p[4][4];   // perspective rows
    float nm[3][3];  // inverse-transpose of modelview's 3x3 block, rows
    float lp[3], lc[3];
};

// One output per statement of the shader, per component. `__restrict` on every pointer tells the
// compiler that no output overwrites an input, which is what lets it vectorise without runtime
// alias checks on 23 pointers.
void phong_soa_loop(const SoAScene s, size_t n, const float* __restrict u, const float* __restrict v,
                    const float* __restrict nx, const float* __restrict ny, const float* __restrict nz,
                    const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                    float* __restrict hvx, float* __restrict hvy, float* __restrict hvz, float* __restrict uo,
                    float* __restrict vo, float* __restrict nvx, float* __restrict nvy, float* __restrict nvz,
                    float* __restrict ecr, float* __restrict ecg, float* __restrict ecb, float* __restrict pdx,
                    float* __restrict pdy, float* __restrict pdz, float* __restrict pdw) {
    for (size_t i = 0; i < n; ++i) {
        const float x = px[i], y = py[i], z = pz[i];
        const float pvx = s.m[0][0] * x + s.m[0][1] * y + s.m[0][2] * z + s.m[0][3];
        const float pvy = s.m[1][0] * x + s.m[1][1] * y + s.m[1][2] * z + s.m[1][3];
        const float pvz = s.m[2][0] * x + s.m[2][1] * y + s.m[2][2] * z + s.m[2][3];
        pdx[i] = s.p[0][0] * pvx + s.p[0][1] * pvy + s.p[0][2] * pvz + s.p[0][3];
        pdy[i] = s.p[1][0] * pvx + s.p[1][1] * pvy + s.p[1][2] * pvz + s.p[1][3];
        pdz[i] = s.p[2][0] * pvx + s.p[2][1] * pvy + s.p[2][2] * pvz + s.p[2][3];
        pdw[i] = s.p[3][0] * pvx + s.p[3][1] * pvy + s.p[3][2] * pvz + s.p[3][3];

        const float ax = nx[i], ay = ny[i], az = nz[i];
        const float tx = s.nm[0][0] * ax + s.nm[0][1] * ay + s.nm[0][2] * az;
        const float ty = s.nm[1][0] * ax + s.nm[1][1] * ay + s.nm[1][2] * az;
        const float tz = s.nm[2][0] * ax + s.nm[2][1] * ay + s.nm[2][2] * az;
        const float tinv = 1.0f / std::sqrt(tx * tx + ty * ty + tz * tz);
        const float nvxi = tx * tinv, nvyi = ty * tinv, nvzi = tz * tinv;
        nvx[i] = nvxi, nvy[i] = nvyi, nvz[i] = nvzi;

        float lx = s.lp[0] - pvx, ly = s.lp[1] - pvy, lz = s.lp[2] - pvz;
        const float rsq = 1.0f / (lx * lx + ly * ly + lz * lz);
        const float r = std::sqrt(rsq);
        lx *= r, ly *= r, lz *= r;
        const float ct = std::max(0.0f, nvxi * lx + nvyi * ly + nvzi * lz);
        ecr[i] = s.lc[0] * rsq * ct;
        ecg[i] = s.lc[1] * rsq * ct;
        ecb[i] = s.lc[2] * rsq * ct;

        const float pinv = 1.0f / std::sqrt(pvx * pvx + pvy * pvy + pvz * pvz);
        const float hx = lx - pvx * pinv, hy = ly - pvy * pinv, hz = lz - pvz * pinv;
        const float hinv = 1.0f / std::sqrt(hx * hx + hy * hy + hz * hz);
        hvx[i] = hx * hinv, hvy[i] = hy * hinv, hvz[i] = hz * hinv;

        uo[i] = u[i], vo[i] = v[i];
    }
}

}  // namespace

void phong_soa(const PhongScene& scene, const float* const* in, float* const* out, size_t n) {
    SoAScene s;
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(scene.modelview)));
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) s.m[r][c] = scene.modelview[c][r];  // GLM is column-major
        for (int c = 0; c < 3; ++c) s.nm[r][c] = normal_matrix[c][r];
        s.lp[r] = scene.light_position[r];
        s.lc[r] = scene.light_color[r];
    }
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) s.p[r][c] = scene.perspective[c][r];
    phong_soa_loop(s, n, in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], out[0], out[1], out[2], out[3], out[4],
                   out[5], out[6], out[7], out[8], out[9], out[10], out[11], out[12], out[13], out[14]);
}

}  // namespace smash::bench
