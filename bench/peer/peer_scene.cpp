#include "peer_scene.hpp"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <stdexcept>

namespace smash::peer {

namespace {

constexpr double pi = 3.14159265358979323846;

void make_sphere(PeerScene& s, int stacks, int slices, double r) {
    s.vertices.reserve(size_t(stacks + 1) * (slices + 1) * PeerScene::floats_per_vertex);
    for (int i = 0; i <= stacks; ++i)
        for (int j = 0; j <= slices; ++j) {
            const double theta = pi * i / stacks, phi = 2 * pi * j / slices;
            const double n[3] = {-std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
            // p = r * n is rounded from double, so that it is the float nearest the exact point.
            const float v[8] = {float(r * n[0]), float(r * n[1]), float(r * n[2]),           float(n[0]),
                                float(n[1]),     float(n[2]),     float(double(j) / slices), float(double(i) / stacks)};
            s.vertices.insert(s.vertices.end(), v, v + 8);
        }
    auto index = [&](int i, int j) { return uint32_t(i * (slices + 1) + j); };
    s.indices.reserve(size_t(stacks - 1) * slices * 6);
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
            if (i != 0) s.indices.insert(s.indices.end(), {a, b, d});
            if (i != stacks - 1) s.indices.insert(s.indices.end(), {d, b, c});
        }
}

TextureLevel make_level(int w, int h) {
    TextureLevel l;
    l.width = w;
    l.height = h;
    l.rgba8.assign(size_t(w) * h * 4, 0);
    return l;
}

// Level k+1 is the 2x2 box average of level k. The scene's colours make every average an exact
// integer/255, so every level is exact in bytes; a remainder would be a bug here.
MipChain make_mips(TextureLevel level0) {
    MipChain chain;
    chain.push_back(std::move(level0));
    while (chain.back().width > 1 || chain.back().height > 1) {
        const TextureLevel& src = chain.back();
        TextureLevel dst = make_level(std::max(1, src.width / 2), std::max(1, src.height / 2));
        for (int y = 0; y < dst.height; ++y)
            for (int x = 0; x < dst.width; ++x)
                for (int c = 0; c < 4; ++c) {
                    int sum = 0;
                    for (int dy = 0; dy < 2; ++dy)
                        for (int dx = 0; dx < 2; ++dx)
                            sum += src.rgba8[(size_t(2 * y + dy) * src.width + (2 * x + dx)) * 4 + c];
                    if (sum % 4 != 0) throw std::logic_error("peer scene: a mip average is not an integer/255");
                    dst.rgba8[(size_t(y) * dst.width + x) * 4 + c] = uint8_t(sum / 4);
                }
        chain.push_back(std::move(dst));
    }
    return chain;
}

void set_texel(TextureLevel& l, int x, int y, uint8_t r, uint8_t g, uint8_t b) {
    uint8_t* t = &l.rgba8[(size_t(y) * l.width + x) * 4];
    t[0] = r, t[1] = g, t[2] = b, t[3] = 255;
}

uint8_t quantise(double v) { return uint8_t(std::lround(255.0 * v)); }

// gluPerspective, GL clip space (z in [-w, w]).
glm::dmat4 glu_perspective(double fovy_deg, double aspect, double near, double far) {
    const double f = 1.0 / std::tan(fovy_deg * pi / 360.0);
    glm::dmat4 m(0.0);
    m[0][0] = f / aspect;
    m[1][1] = f;
    m[2][2] = (far + near) / (near - far);
    m[2][3] = -1.0;
    m[3][2] = 2.0 * far * near / (near - far);
    return m;
}

}  // namespace

const char* shading_name(Shading s) { return s == Shading::phong ? "phong" : "marble"; }

const int perlin_permutation[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

PeerScene make_peer_scene(int width, int height, int stacks, int slices) {
    if (stacks < 2 || slices < 3 ||
        int64_t(stacks + 1) * (slices + 1) > (int64_t(1) << 31) / PeerScene::floats_per_vertex)
        throw std::invalid_argument(
            "peer scene: a sphere of " + std::to_string(stacks) + " stacks and " + std::to_string(slices) +
            " slices cannot be made: give stacks >= 2, slices >= 3 and fewer than 2^28 vertices");
    PeerScene s;
    s.width = width;
    s.height = height;
    make_sphere(s, stacks, slices, 0.75);

    s.modelview_d = glm::lookAt(glm::dvec3(0, 0, 3), glm::dvec3(0, 0, 0), glm::dvec3(0, 1, 0));
    if (s.modelview_d != glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, -3)))
        throw std::logic_error("peer scene: lookAt is not translate(0,0,-3)");
    s.perspective_d = glu_perspective(45.0, double(width) / height, 0.1, 100.0);
    s.modelview = glm::mat4(s.modelview_d);
    s.perspective = glm::mat4(s.perspective_d);
    s.normal_matrix = glm::mat3(1.0f);

    TextureLevel kd = make_level(256, 256), ks = make_level(256, 256);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            if (((x >> 5) ^ (y >> 5)) & 1) set_texel(kd, x, y, 232, 216, 180);
            else set_texel(kd, x, y, 204, 64, 40);
            const uint8_t g = ((x >> 3) & 1) ? 40 : 240;
            set_texel(ks, x, y, g, g, g);
        }
    s.kd_tex = make_mips(std::move(kd));
    s.ks_tex = make_mips(std::move(ks));

    s.kd_tab = make_level(256, 1);
    s.ks_tab = make_level(256, 1);
    for (int i = 0; i < 256; ++i) {
        const double t = (i + 0.5) / 256, v = 0.5 + 0.5 * std::sin(2 * pi * t);
        set_texel(s.kd_tab, i, 0, quantise(0.25 + 0.70 * v), quantise(0.22 + 0.66 * v), quantise(0.30 + 0.58 * v));
        const uint8_t g = quantise(0.10 + 0.60 * v);
        set_texel(s.ks_tab, i, 0, g, g, g);
    }

    // Symmetric, so GLSL's column-major upload and glm's indexing agree either way.
    s.marble_a = glm::dmat3(1.0, 0.4, 0.0, 0.4, 0.5, 0.2, 0.0, 0.2, 0.25);

    bool seen[256] = {};
    for (int p : perlin_permutation) seen[p] = true;
    for (bool b : seen)
        if (!b) throw std::logic_error("peer scene: the Perlin table is not a permutation");
    return s;
}

std::string glsl_vertex_shader() {
    return R"(#version 330 core
layout(location = 0) in vec3 pm;
layout(location = 1) in vec3 nm;
layout(location = 2) in vec2 uv_in;
uniform mat4 modelview;
uniform mat4 perspective;
uniform mat3 normal_matrix;
uniform vec3 light_position;
uniform vec3 light_color;
out vec3 nv;
out vec3 hv;
out vec3 ec;
out vec2 uv;
out vec3 xm;
void main() {
    vec4 pv4 = modelview * vec4(pm, 1.0);  vec3 pv = pv4.xyz;
    gl_Position = perspective * pv4;
    nv  = normalize(normal_matrix * nm);
    vec3 lvv = light_position - pv;
    float rsq = 1.0 / dot(lvv, lvv);
    lvv *= sqrt(rsq);
    ec  = light_color * rsq * max(0.0, dot(nv, lvv));
    vec3 vv = -normalize(pv);
    hv  = normalize(lvv + vv);
    uv  = uv_in;   xm = pm;   // xm (model-space position) is only read by marble
}
)";
}

namespace {

const char* phong_source = R"(#version 330 core
in vec3 nv;
in vec3 hv;
in vec3 ec;
in vec2 uv;
in vec3 xm;
uniform sampler2D kd_tex;
uniform sampler2D ks_tex;
layout(location = 0) out vec4 frag;
void main() {
    vec3 kd = texture(kd_tex, uv).rgb;
    vec3 ks = texture(ks_tex, uv).rgb;
    float c = max(dot(normalize(hv), normalize(nv)), 0.0);
    vec3 fc = (kd + ks * pow(c, 40.0)) * ec;
    frag = vec4(fc, 1.0);
}
)";

// Perlin's improved noise (2002 reference) with the 256-entry table indexed perm[i & 255], which
// equals his doubled 512-entry table at every index the algorithm forms (at most 511).
const char* marble_body = R"(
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
in vec3 nv;
in vec3 hv;
in vec3 ec;
in vec2 uv;
in vec3 xm;
uniform mat3 A;
uniform sampler1D kd_tab;
uniform sampler1D ks_tab;
layout(location = 0) out vec4 frag;
void main() {
    vec3 x = 4.0 * xm;                                   // marble_scale = 4
    float u = dot(x, A * x) + turbulence(x);
    vec3 kd = texture(kd_tab, u).rgb;                    // 1D colour tables
    vec3 ks = texture(ks_tab, u).rgb;
    float c = max(dot(normalize(hv), normalize(nv)), 0.0);
    frag = vec4((kd + ks * pow(c, 40.0)) * ec, 1.0);
}
)";

}  // namespace

std::string glsl_fragment_shader(Shading s) {
    if (s == Shading::phong) return phong_source;
    std::string src = "#version 330 core\nconst int perm[256] = int[256](";
    for (int i = 0; i < 256; ++i) src += std::to_string(perlin_permutation[i]) + (i < 255 ? "," : ");\n");
    return src + marble_body;
}

}  // namespace smash::peer
