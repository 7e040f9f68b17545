#include "inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>

namespace smash::limits {

AlignedFloats::AlignedFloats(size_t n) : size(n) {
    if (n == 0) return;
    void* p = std::aligned_alloc(64, (n * sizeof(float) + 63) / 64 * 64);
    if (!p) throw std::bad_alloc();
    data.reset(static_cast<float*>(p));
}

namespace {

constexpr double pi = 3.14159265358979323846;

// The scene's view-space point seen through pixel centre (px, py) (window coordinates, y up) on
// the sphere of radius 0.75 at (0, 0, -3); the ray's nearest hit, or the grazing point where it
// misses by rounding. Also its window depth.
struct Hit {
    double p[3];
    double depth;
};

Hit hit(const peer::PeerScene& s, double px, double py) {
    const glm::dmat4& P = s.perspective_d;
    // The inverse of gluPerspective's x and y rows: view direction at z = -1.
    const double d[3] = {(2 * px / s.width - 1) / P[0][0], (2 * py / s.height - 1) / P[1][1], -1};
    const double c[3] = {0, 0, -3}, r = 0.75;
    const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double b = d[0] * c[0] + d[1] * c[1] + d[2] * c[2];
    const double disc = b * b - a * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - r * r);
    const double t = (b - std::sqrt(std::max(disc, 0.0))) / a;
    Hit h{{t * d[0], t * d[1], t * d[2]}, 0};
    const double clip_z = P[2][2] * h.p[2] + P[3][2], clip_w = -h.p[2];
    h.depth = 0.5 * clip_z / clip_w + 0.5;
    return h;
}

// The sphere's (u, v) at a view-space point: n = (-sin t sin f, cos t, -sin t cos f), u = f / 2pi,
// v = t / pi.
void uv_at(const double p[3], double& u, double& v) {
    const double n[3] = {p[0] / 0.75, p[1] / 0.75, (p[2] + 3) / 0.75};
    v = std::acos(std::clamp(n[1], -1.0, 1.0)) / pi;
    double f = std::atan2(-n[0], -n[2]);
    if (f < 0) f += 2 * pi;
    u = f / (2 * pi);
}

double wrapped(double du) { return du - std::round(du); }  // repeat: the nearer way round

void shade_inputs(const peer::PeerScene& s, peer::Shading which, int x, int y, float* in, int lanes) {
    const Hit h = hit(s, x + 0.5, y + 0.5);
    const double* pv = h.p;
    const double n[3] = {pv[0] / 0.75, pv[1] / 0.75, (pv[2] + 3) / 0.75};
    double l[3] = {s.light_position[0] - pv[0], s.light_position[1] - pv[1], s.light_position[2] - pv[2]};
    const double rsq = 1 / (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    for (double& c : l) c *= std::sqrt(rsq);
    const double lit = rsq * std::max(0.0, n[0] * l[0] + n[1] * l[1] + n[2] * l[2]);
    const double pl = std::sqrt(pv[0] * pv[0] + pv[1] * pv[1] + pv[2] * pv[2]);
    double hv[3] = {l[0] - pv[0] / pl, l[1] - pv[1] / pl, l[2] - pv[2] / pl};
    const double hl = std::sqrt(hv[0] * hv[0] + hv[1] * hv[1] + hv[2] * hv[2]);
    auto set = [&](int k, double value) { in[k * lanes] = float(value); };
    for (int c = 0; c < 3; ++c) {
        set(nv_x + c, n[c]);
        set(hv_x + c, hv[c] / hl);
        set(ec_r + c, s.light_color[c] * lit);
    }
    set(in_z, h.depth);
    if (which == peer::Shading::marble) {
        set(in_xm_x, n[0] * 0.75), set(in_xm_y, n[1] * 0.75), set(in_xm_z, n[2] * 0.75);
        return;
    }
    double u, v, ux, vx, uy, vy;
    uv_at(pv, u, v);
    uv_at(hit(s, x + 1.5, y + 0.5).p, ux, vx);
    uv_at(hit(s, x + 0.5, y + 1.5).p, uy, vy);
    const double dx = wrapped(ux - u) * 256, dxv = (vx - v) * 256, dy = wrapped(uy - u) * 256, dyv = (vy - v) * 256;
    set(in_u, u), set(in_v, v), set(in_rho2, std::max(std::max(dx * dx + dxv * dxv, dy * dy + dyv * dyv), 1e-12));
}

}  // namespace

Spans make_spans(const peer::PeerScene& scene, const peer::Image& frame, peer::Shading which, int lanes,
                 int64_t fragments) {
    if (frame.width != scene.width || frame.height != scene.height || scene.width % lanes)
        throw std::invalid_argument("bench/limits: the frame must be the scene's size, its width a multiple of " +
                                    std::to_string(lanes));
    Spans s;
    s.lanes = lanes;
    for (int y = 0; y < frame.height; ++y)
        for (int x0 = 0; x0 < frame.width; x0 += lanes) {
            uint32_t mask = 0;
            for (int l = 0; l < lanes; ++l)
                if (frame.rgba[(size_t(y) * frame.width + x0 + l) * 4 + 3] == 1.0f) mask |= 1u << l;
            if (!mask) continue;
            s.pixel.push_back(y * frame.width + x0);
            s.mask.push_back(mask);
            s.covered += __builtin_popcount(mask);
        }
    if (s.pixel.empty()) throw std::invalid_argument("bench/limits: the frame covers no pixel");
    s.fragments = s.covered;
    for (size_t i = 0; s.fragments < fragments; ++i) {  // shaded twice: the first spans again
        s.pixel.push_back(s.pixel[i]);
        s.mask.push_back(s.mask[i]);
        s.fragments += __builtin_popcount(s.mask[i]);
    }
    const size_t block = size_t(input_count) * lanes;
    s.inputs = AlignedFloats(s.count() * block);
    std::memset(s.inputs.get(), 0, s.inputs.size * sizeof(float));
    for (size_t i = 0; i < s.count(); ++i) {
        float* in = s.inputs.get() + i * block;
        for (int l = 0; l < lanes; ++l) {
            const int p = s.pixel[i] + l;
            if (s.mask[i] >> l & 1) {
                shade_inputs(scene, which, p % scene.width, p / scene.width, in + l, lanes);
            } else {  // a lane off: inputs that take no special path (a unit normal, a positive footprint)
                in[nv_z * lanes + l] = in[hv_z * lanes + l] = in[in_rho2 * lanes + l] = 1;
            }
        }
    }
    return s;
}

Textures make_textures(const peer::PeerScene& scene) {
    Textures t;
    auto words = [](const peer::TextureLevel& l, std::vector<uint32_t>& out) {
        for (size_t i = 0, n = size_t(l.width) * l.height; i < n; ++i) {
            const uint8_t* c = &l.rgba8[4 * i];
            out.push_back(uint32_t(c[0]) | uint32_t(c[1]) << 8 | uint32_t(c[2]) << 16 | uint32_t(c[3]) << 24);
        }
    };
    for (const peer::TextureLevel& l : scene.kd_tex) {
        if (l.width != l.height || (256 >> t.level_offset.size()) != l.width)
            throw std::logic_error("bench/limits: the loops assume 256x256 textures with 9 levels");
        t.level_offset.push_back(int32_t(t.kd.size()));
        words(l, t.kd);
    }
    for (const peer::TextureLevel& l : scene.ks_tex) words(l, t.ks);
    t.kd.push_back(0), t.ks.push_back(0);  // read (and unused) by the 64-bit gather of the very last texel
    if (t.level_offset.size() != 9 || t.ks.size() != t.kd.size() || t.kd.size() != 87382)
        throw std::logic_error("bench/limits: kd and ks must be 256x256 with 9 levels");
    words(scene.kd_tab, t.kd_tab);
    words(scene.ks_tab, t.ks_tab);
    for (int k = 0; k < 512; ++k) t.perm512.push_back(peer::perlin_permutation[k & 255]);
    for (int k = 0; k < 256; ++k) t.perm_bytes[k] = uint8_t(peer::perlin_permutation[k]);
    return t;
}

}  // namespace smash::limits
