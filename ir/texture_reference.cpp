#include <algorithm>
#include <cmath>

#include "smash/ir/texture.hpp"

namespace smash::ir {

// clang-format off
const int perlin_permutation[512] = {
#define SMASH_PERLIN                                                                                        \
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69, 142, 8, 99,    \
        37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11,   \
        32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175, 74, 165, 71, 134, 139,    \
        48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230, 220, 105, 92, 41, 55, 46, 245,   \
        40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76, 132, 187, 208, 89, 18, 169, 200, 196, \
        135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173, 186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, \
        38, 147, 118, 126, 255, 82, 85, 212, 207, 206, 59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183,    \
        170, 213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253,   \
        19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238,    \
        210, 144, 12, 191, 179, 162, 241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199,     \
        106, 157, 184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29,  \
        24, 72, 243, 141, 128, 195, 78, 66, 215, 61, 156, 180
    SMASH_PERLIN, SMASH_PERLIN
#undef SMASH_PERLIN
};
// clang-format on

namespace {

int wrap_index(int i, int n, Wrap w) {
    switch (w) {
    case Wrap::Repeat: {
        const int m = i % n;
        return m < 0 ? m + n : m;
    }
    case Wrap::Clamp: return std::clamp(i, 0, n - 1);
    case Wrap::Mirror: {
        const int p = 2 * n;
        int m = i % p;
        if (m < 0) m += p;
        return m < n ? m : p - 1 - m;
    }
    }
    return 0;
}

// A non-finite texel coordinate reads as 0; huge ones are clamped to +-2^24 before indexing.
double sanitize(double x) { return std::isfinite(x) ? std::clamp(x, -16777216.0, 16777216.0) : 0.0; }

// Cube maps: the major axis picks the face (ties: x before y before z), then (s, t) on it as in
// the OpenGL specification's cube-map table.
void cube_face(const double* d, int& face, double& s, double& t) {
    const double ax = std::fabs(d[0]), ay = std::fabs(d[1]), az = std::fabs(d[2]);
    double sc, tc, ma;
    if (ax >= ay && ax >= az) {
        face = d[0] >= 0 ? 0 : 1, ma = ax;
        sc = d[0] >= 0 ? -d[2] : d[2], tc = -d[1];
    } else if (ay >= az) {
        face = d[1] >= 0 ? 2 : 3, ma = ay;
        sc = d[0], tc = d[1] >= 0 ? d[2] : -d[2];
    } else {
        face = d[2] >= 0 ? 4 : 5, ma = az;
        sc = d[2] >= 0 ? d[0] : -d[0], tc = -d[1];
    }
    if (!(ma > 0)) ma = 1;  // the zero (or NaN) direction reads face 0's centre region
    s = 0.5 * (sc / ma + 1.0);
    t = 0.5 * (tc / ma + 1.0);
}

void sample_level(const TextureBinding& b, const TextureData& t, int level, const double* u, int dims, int layer,
                  const Wrap* wraps, double* out) {
    const int size[3] = {t.width[level], t.height[level], t.depth[level]};
    const bool linear = static_cast<Filter>(b.filter) == Filter::Linear;
    int i0[3] = {0, 0, 0};
    double f[3] = {0, 0, 0};
    for (int a = 0; a < dims; ++a) {
        // Repeat takes the coordinate's fraction first (exact), mirror the fraction of u/2 over a
        // doubled period; so huge coordinates keep their sub-texel position.
        double ua = u[a], n = size[a];
        if (wraps[a] == Wrap::Repeat) ua -= std::floor(ua);
        if (wraps[a] == Wrap::Mirror) ua = 2 * (ua / 2 - std::floor(ua / 2));
        const double x = sanitize(linear ? ua * n - 0.5 : ua * n);
        i0[a] = static_cast<int>(std::floor(x));
        f[a] = linear ? x - std::floor(x) : 0.0;
    }
    for (int c = 0; c < 4; ++c) out[c] = 0;
    const int corners = linear ? 1 << dims : 1;
    for (int k = 0; k < corners; ++k) {
        double w = 1;
        int idx[3] = {0, 0, layer};
        for (int a = 0; a < dims; ++a) {
            const int bit = (k >> a) & 1;
            w *= bit ? f[a] : 1 - f[a];
            idx[a] = wrap_index(i0[a] + bit, size[a], wraps[a]);
        }
        const long texel = t.offset[level] + (static_cast<long>(idx[2]) * size[1] + idx[1]) * size[0] + idx[0];
        if (static_cast<TexelFormat>(b.format) == TexelFormat::Unorm8) {
            const uint32_t word = static_cast<const uint32_t*>(t.texels)[texel];
            for (int c = 0; c < 4; ++c) out[c] += w * (((word >> (8 * c)) & 255u) / 255.0);
        } else {
            for (int c = 0; c < 4; ++c) out[c] += w * static_cast<const float*>(t.texels)[4 * texel + c];
        }
    }
}

}  // namespace

void reference_sample(const TextureBinding& b, const TextureData& t, const double* coord, double lod, double* out) {
    const TextureKind kind = b.kind;
    double u[3] = {coord[0], 0, 0};
    int dims = coordinate_width(kind), layer = 0;
    Wrap wraps[3] = {static_cast<Wrap>(b.wrap[0]), static_cast<Wrap>(b.wrap[1]), static_cast<Wrap>(b.wrap[2])};
    if (kind == TextureKind::Cube) {
        cube_face(coord, layer, u[0], u[1]);
        dims = 2;
        wraps[0] = wraps[1] = Wrap::Clamp;
    } else {
        for (int a = 1; a < dims; ++a) u[a] = coord[a];
    }
    const double top = t.levels - 1;
    const double l = std::isnan(lod) ? 0.0 : std::clamp(lod, 0.0, top);
    double a[4], bb[4];
    switch (static_cast<MipFilter>(b.mip)) {
    case MipFilter::None: sample_level(b, t, 0, u, dims, layer, wraps, out); break;
    case MipFilter::Nearest:
        sample_level(b, t, static_cast<int>(std::min(std::floor(l + 0.5), top)), u, dims, layer, wraps, out);
        break;
    case MipFilter::Linear: {
        const int l0 = static_cast<int>(std::floor(l));
        const int l1 = std::min(l0 + 1, t.levels - 1);
        const double f = l - l0;
        // A level of weight 0 is not read (so an integral lod reads one level, whatever the
        // next holds).
        sample_level(b, t, l0, u, dims, layer, wraps, a);
        if (f > 0) sample_level(b, t, l1, u, dims, layer, wraps, bb);
        for (int c = 0; c < 4; ++c) out[c] = f > 0 ? a[c] + f * (bb[c] - a[c]) : a[c];
        break;
    }
    }
}

double reference_lod(const TextureBinding& b, const TextureData& t, const double* dx, const double* dy) {
    const int dims = coordinate_width(b.kind);
    // Cube maps: directions are taken as unit vectors, a face spans 2 units over width texels.
    double sx = 0, sy = 0;
    for (int a = 0; a < dims; ++a) {
        const double n = b.kind == TextureKind::Cube ? t.width[0] / 2.0
                         : a == 0                    ? t.width[0]
                         : a == 1                    ? t.height[0]
                                                     : t.depth[0];
        sx += dx[a] * n * dx[a] * n;
        sy += dy[a] * n * dy[a] * n;
    }
    const double rho2 = std::max(sx, sy);
    if (!(rho2 > 0)) return 0;  // zero (or NaN) derivatives: the base level
    const double l = 0.5 * std::log2(rho2);
    return std::clamp(l, 0.0, static_cast<double>(t.levels - 1));
}

namespace {

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
double lerp(double t, double a, double b) { return a + t * (b - a); }
double grad(int hash, double x, double y, double z) {
    const int h = hash & 15;
    const double u = h < 8 ? x : y;
    const double v = h < 4 ? y : h == 12 || h == 14 ? x : z;
    return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

}  // namespace

double grad4(int hash, double x, double y, double z, double w) {
    const int h = hash & 31;
    const double a = h < 24 ? x : y, b = h < 16 ? y : z, c = h < 8 ? z : w;
    return ((h & 1) ? -a : a) + ((h & 2) ? -b : b) + ((h & 4) ? -c : c);
}

// The gradient by forward differentiation of the same interpolation: each corner's value is
// linear in the fraction (its gradient is the corner's gradient vector), the fade weights have
// fade'(t) = 30 t^2 (t - 1)^2.
void reference_noise_gradient(const double* point, int n, double* out) {
    const int dims = n == 4 ? 4 : 3;
    double c[4] = {0, 0, 0, 0};
    for (int a = 0; a < n; ++a) c[a] = point[a];
    int cell[4];
    double f[4];
    for (int a = 0; a < dims; ++a) {
        c[a] -= 256 * std::floor(c[a] / 256);
        cell[a] = static_cast<int>(std::floor(c[a])) & 255;
        f[a] = c[a] - std::floor(c[a]);
    }
    const int* p = perlin_permutation;
    // Value and gradient of each corner, then interpolated axis by axis (x first).
    double v[16], g[16][4];
    const int corners = 1 << dims;
    for (int k = 0; k < corners; ++k) {
        int h;
        double q[4];
        for (int a = 0; a < dims; ++a) q[a] = f[a] - ((k >> a) & 1);
        if (dims == 3) {
            const int A = p[cell[0] + (k & 1)] + cell[1] + ((k >> 1) & 1);
            h = p[p[A] + cell[2] + ((k >> 2) & 1)];
            v[k] = grad(h, q[0], q[1], q[2]);
            g[k][0] = grad(h, 1, 0, 0), g[k][1] = grad(h, 0, 1, 0), g[k][2] = grad(h, 0, 0, 1);
        } else {
            const int h1 = p[cell[0] + (k & 1)] + cell[1] + ((k >> 1) & 1);
            const int h2 = p[h1] + cell[2] + ((k >> 2) & 1);
            h = p[p[h2] + cell[3] + ((k >> 3) & 1)];
            v[k] = grad4(h, q[0], q[1], q[2], q[3]);
            for (int a = 0; a < 4; ++a) g[k][a] = grad4(h, a == 0, a == 1, a == 2, a == 3);
        }
    }
    for (int a = 0, m = corners; a < dims; ++a, m /= 2) {
        const double t = fade(f[a]), dt = 30 * f[a] * f[a] * (f[a] - 1) * (f[a] - 1);
        for (int k = 0; k < m / 2; ++k) {
            const double lo = v[2 * k], hi = v[2 * k + 1];
            for (int i = 0; i < dims; ++i)
                g[k][i] = g[2 * k][i] + t * (g[2 * k + 1][i] - g[2 * k][i]) + (i == a ? dt * (hi - lo) : 0);
            v[k] = lerp(t, lo, hi);
        }
    }
    const double scale = dims == 4 ? noise_4d_scale : 1.0;
    for (int a = 0; a < n; ++a) out[a] = g[0][a] * scale;
}

// Perlin's reference, line for line, after wrapping the point to the period (256).
double reference_noise(double x, double y, double z) {
    x -= 256 * std::floor(x / 256), y -= 256 * std::floor(y / 256), z -= 256 * std::floor(z / 256);
    const int* p = perlin_permutation;
    const int X = static_cast<int>(std::floor(x)) & 255, Y = static_cast<int>(std::floor(y)) & 255,
              Z = static_cast<int>(std::floor(z)) & 255;
    x -= std::floor(x), y -= std::floor(y), z -= std::floor(z);
    const double u = fade(x), v = fade(y), w = fade(z);
    const int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z, B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
    return lerp(w,
                lerp(v, lerp(u, grad(p[AA], x, y, z), grad(p[BA], x - 1, y, z)),
                     lerp(u, grad(p[AB], x, y - 1, z), grad(p[BB], x - 1, y - 1, z))),
                lerp(v, lerp(u, grad(p[AA + 1], x, y, z - 1), grad(p[BA + 1], x - 1, y, z - 1)),
                     lerp(u, grad(p[AB + 1], x, y - 1, z - 1), grad(p[BB + 1], x - 1, y - 1, z - 1))));
}

// The 4D extension: the same hashing through a fourth level of the permutation, 32 gradients
// from 3 of the 4 coordinates (grad4), quadrilinear fade interpolation, scaled by 1/1.5 (see
// noise_4d_scale) so the result stays in [-1, 1].
double reference_noise4(double x, double y, double z, double w) {
    double c[4] = {x, y, z, w};
    int cell[4];
    double f[4], u[4];
    for (int a = 0; a < 4; ++a) {
        c[a] -= 256 * std::floor(c[a] / 256);
        cell[a] = static_cast<int>(std::floor(c[a])) & 255;
        f[a] = c[a] - std::floor(c[a]);
        u[a] = fade(f[a]);
    }
    const int* p = perlin_permutation;
    double corner[16];
    for (int k = 0; k < 16; ++k) {
        const int bx = k & 1, by = (k >> 1) & 1, bz = (k >> 2) & 1, bw = (k >> 3) & 1;
        const int h1 = p[cell[0] + bx] + cell[1] + by;
        const int h2 = p[h1] + cell[2] + bz;
        const int h3 = p[h2] + cell[3] + bw;
        corner[k] = grad4(p[h3], f[0] - bx, f[1] - by, f[2] - bz, f[3] - bw);
    }
    for (int a = 0, n = 16; a < 4; ++a, n /= 2)
        for (int k = 0; k < n / 2; ++k) corner[k] = lerp(u[a], corner[2 * k], corner[2 * k + 1]);
    return corner[0] * noise_4d_scale;
}

}  // namespace smash::ir
