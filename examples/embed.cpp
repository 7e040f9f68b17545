// The README's embedding example: shade your own arrays with a smash kernel, no pipeline.
#include <cstdio>
#include <smash/smash.hpp>

int main() {
    using namespace smash;
    SmAttributeColor3f tint("tint");  // a named attribute, set from the host
    tint = glm::vec3(1.0f, 0.5f, 0.25f);
    // clang-format off
    SmShader shade = SmBeginShader(0, "shade"); {    // capture: nothing is computed here
        SmInputNormal3f n;
        SmInputVector3f l;
        SmOutputColor3f c;
        c = tint * max(0, (normalize(n) | normalize(l)));
    } SmEndShader();
    // clang-format on
    ShaderKernel k = shade.compile();  // JIT once; kernels are re-entrant
    UniformSnapshot u = k.uniforms();  // snapshot of the attributes
    float nx[] = {0, 1}, ny[] = {0, 0}, nz[] = {1, 1}, lx[] = {0, 0}, ly[] = {0, 0}, lz[] = {1, 1};
    float r[2], g[2], b[2];
    const float* in[] = {nx, ny, nz, lx, ly, lz};  // SoA: one array per packet word
    float* out[] = {r, g, b};
    k.run(in, out, 2, u.data());  // any n, from any thread
    std::printf("%g %g %g | %g %g %g\n", r[0], g[0], b[0], r[1], g[1], b[1]);
    return r[0] == 1.0f && g[1] == 0.5f * 0.70710677f ? 0 : 1;
}
