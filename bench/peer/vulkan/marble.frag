#version 450
// The peer scene's marble fragment shader (peer_scene.cpp) for Vulkan: explicit locations and
// bindings, and Perlin's permutation in a storage buffer instead of GL's `const int perm[256]`:
// dynamically indexed as a SPIR-V constant array it makes both Vulkan drivers unusable (SwiftShader
// ~100x slower, bench/peer/README.md). Mesa's GL path turns the constant array into a uniform
// array itself, so the GL peer reads a table from memory too. The rest is word for word the GL one.
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"
layout(set = 0, binding = 3, std430) readonly buffer Permutation { int perm[256]; };
float fade(float t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
float grad(int hash, float x, float y, float z) {
    int h = hash & 15;
    float u = h < 8 ? x : y;
    float v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
    return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}
float noise(vec3 p) {
    vec3 f = floor(p);
    int X = int(f.x) & 255, Y = int(f.y) & 255, Z = int(f.z) & 255;
    float x = p.x - f.x, y = p.y - f.y, z = p.z - f.z;
    float u = fade(x), v = fade(y), w = fade(z);
    int A = perm[X] + Y, AA = perm[A & 255] + Z, AB = perm[(A + 1) & 255] + Z;
    int B = perm[(X + 1) & 255] + Y, BA = perm[B & 255] + Z, BB = perm[(B + 1) & 255] + Z;
    return mix(mix(mix(grad(perm[AA & 255], x, y, z), grad(perm[BA & 255], x - 1.0, y, z), u),
                   mix(grad(perm[AB & 255], x, y - 1.0, z), grad(perm[BB & 255], x - 1.0, y - 1.0, z), u), v),
               mix(mix(grad(perm[(AA + 1) & 255], x, y, z - 1.0), grad(perm[(BA + 1) & 255], x - 1.0, y, z - 1.0), u),
                   mix(grad(perm[(AB + 1) & 255], x, y - 1.0, z - 1.0),
                       grad(perm[(BB + 1) & 255], x - 1.0, y - 1.0, z - 1.0), u), v), w);
}
float turbulence(vec3 x) {
    float t = 0.0, amplitude = 1.0, frequency = 1.0;
    for (int i = 0; i < 4; ++i) {   // N = 4 octaves: sum 0.5^i |noise(2^i x)|
        t += amplitude * abs(noise(frequency * x));
        amplitude *= 0.5;
        frequency *= 2.0;
    }
    return t;
}
layout(location = 0) in vec3 nv;
layout(location = 1) in vec3 hv;
layout(location = 2) in vec3 ec;
layout(location = 4) in vec3 xm;
layout(set = 0, binding = 1) uniform sampler1D kd_tab;
layout(set = 0, binding = 2) uniform sampler1D ks_tab;
layout(location = 0) out vec4 frag;
void main() {
    vec3 x = 4.0 * xm;                                   // marble_scale = 4
    float u = dot(x, A * x) + turbulence(x);
    vec3 kd = texture(kd_tab, u).rgb;                    // 1D colour tables
    vec3 ks = texture(ks_tab, u).rgb;
    float c = max(dot(normalize(hv), normalize(nv)), 0.0);
    frag = vec4((kd + ks * pow(c, 40.0)) * ec, 1.0);
}
