#include "mesh.hpp"

#include <cmath>

namespace smash::examples {

namespace {

constexpr double pi = 3.14159265358979323846;

void push_vertex(Mesh& m, const glm::vec3& p, const glm::vec3& n, float u, float v, const glm::vec3& t1) {
    const glm::vec3 t2 = glm::cross(n, t1);
    const float f[Mesh::stride] = {p.x, p.y, p.z, n.x, n.y, n.z, u, v, t1.x, t1.y, t1.z, t2.x, t2.y, t2.z};
    m.vertices.insert(m.vertices.end(), f, f + Mesh::stride);
}

// Two triangles for the quad (i, j) .. (i + 1, j + 1) of a row-major grid of `columns` vertices a
// row: (a, b, d) and (d, b, c) with b one row on and d one column on, or the mirror order when
// !ccw. Each generator picks the order that winds counter-clockwise seen from outside.
void push_quad(Mesh& m, uint32_t base, int columns, int i, int j, bool ccw) {
    const uint32_t a = base + uint32_t(i * columns + j), b = a + uint32_t(columns), c = b + 1, d = a + 1;
    if (ccw) m.indices.insert(m.indices.end(), {a, b, d, d, b, c});
    else m.indices.insert(m.indices.end(), {a, d, b, d, c, b});
}

}  // namespace

Mesh make_uv_sphere(int stacks, int slices, float radius) {
    Mesh m;
    for (int i = 0; i <= stacks; ++i)
        for (int j = 0; j <= slices; ++j) {
            const double theta = pi * i / stacks, phi = 2 * pi * j / slices;
            const glm::vec3 n(float(-std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                              float(-std::sin(theta) * std::cos(phi)));
            // d n / d phi, normalised analytically so that it stays defined at the poles.
            const glm::vec3 t1(float(-std::cos(phi)), 0.0f, float(std::sin(phi)));
            push_vertex(m, radius * n, n, float(double(j) / slices), float(double(i) / stacks), t1);
        }
    // a = (i, j), b = (i + 1, j) one stack further south, d = (i, j + 1) one slice on along t1:
    // south x t1 is the outward normal, so (a, b, d) is counter-clockwise.
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const uint32_t a = uint32_t(i * (slices + 1) + j), b = a + uint32_t(slices + 1), c = b + 1, d = a + 1;
            if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});           // no sliver at the north pole
            if (i != stacks - 1) m.indices.insert(m.indices.end(), {d, b, c});  // nor at the south pole
        }
    return m;
}

Mesh make_torus(int rings, int sides, float major, float minor) {
    Mesh m;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= sides; ++j) {
            const double a = 2 * pi * i / rings, b = 2 * pi * j / sides;
            const glm::vec3 radial(float(std::cos(a)), 0.0f, float(-std::sin(a)));
            const glm::vec3 n = float(std::cos(b)) * radial + glm::vec3(0.0f, float(std::sin(b)), 0.0f);
            const glm::vec3 t1(float(-std::sin(a)), 0.0f, float(-std::cos(a)));  // d radial / d a
            push_vertex(m, major * radial + minor * n, n, float(double(i) / rings), float(double(j) / sides), t1);
        }
    // Row i + 1 is further along t1, column j + 1 further round the tube: t1 x (the tube's
    // direction) is the normal, so (a, b, d) is counter-clockwise.
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < sides; ++j) push_quad(m, 0, sides + 1, i, j, true);
    return m;
}

Mesh make_box(const glm::vec3& h, int n) {
    Mesh m;
    // Each face: normal, and the directions of +u and +v with u x v = normal (so CCW order).
    struct Face {
        glm::vec3 normal, u, v;
    };
    const Face faces[6] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},
        {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    for (const Face& f : faces) {
        const uint32_t base = uint32_t(m.vertex_count());
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                const float s = float(j) / n, t = float(i) / n;
                const glm::vec3 p = h * (f.normal + (2 * s - 1) * f.u + (2 * t - 1) * f.v);
                push_vertex(m, p, f.normal, s, t, f.u);
            }
        // Row i + 1 is along +v, column j + 1 along +u: (a, d, b) turns from u to v, CCW.
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) push_quad(m, base, n + 1, i, j, false);
    }
    return m;
}

Mesh make_ground(float half_x, float half_z, int nx, int nz, float tile) {
    Mesh m;
    for (int i = 0; i <= nz; ++i)
        for (int j = 0; j <= nx; ++j) {
            const float x = -half_x + 2 * half_x * j / nx, z = -half_z + 2 * half_z * i / nz;
            push_vertex(m, {x, 0, z}, {0, 1, 0}, x / tile, z / tile, {1, 0, 0});
        }
    // Row i + 1 is along +z, column j + 1 along +x: seen from +y, (a, b, d) turns from +z to +x,
    // counter-clockwise.
    for (int i = 0; i < nz; ++i)
        for (int j = 0; j < nx; ++j) push_quad(m, 0, nx + 1, i, j, true);
    return m;
}

}  // namespace smash::examples
