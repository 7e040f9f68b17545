#include "paper_shaders.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace smash::reference {

namespace {

glm::dvec3 vec3(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

// What every paper vertex shader shares: the matrices and light promoted to double.
struct Stage {
    glm::dmat4 modelview, perspective;
    glm::dmat3 normal_matrix;  // n * inverse(modelview) for a row vector n
    glm::dvec3 light_position, light_color;
    int width, height;

    Stage(const examples::PhongAttributes& a, int w, int h)
        : modelview(a.modelview.value()), perspective(a.perspective.value()),
          normal_matrix(glm::transpose(glm::inverse(glm::dmat3(modelview)))),
          light_position(vec3(a.light_position.value())), light_color(vec3(a.light_color.value())), width(w),
          height(h) {}

    glm::dvec3 eye(glm::dvec3 pm) const { return glm::dvec3(modelview * glm::dvec4(pm, 1)); }
    WindowVertex window(glm::dvec3 pv) const { return to_window(perspective * glm::dvec4(pv, 1), width, height); }
    // The unit light vector, the irradiance and the half vector at VCS point pv with normal nv.
    void light(glm::dvec3 pv, glm::dvec3 nv, glm::dvec3& lvv, glm::dvec3& ec, glm::dvec3& hv) const {
        lvv = light_position - pv;
        const double rsq = 1 / glm::dot(lvv, lvv);
        lvv *= std::sqrt(rsq);
        ec = light_color * rsq * std::max(0.0, glm::dot(nv, lvv));
        hv = glm::normalize(lvv - glm::normalize(pv));
    }
};

glm::dvec3 at3(const Vertices& v, size_t i, int offset) {
    const float* a = v.data + i * v.stride + offset;
    return {a[0], a[1], a[2]};
}

void push(std::vector<double>& out, std::initializer_list<glm::dvec3> vectors) {
    for (const glm::dvec3& x : vectors) out.insert(out.end(), {x.x, x.y, x.z});
}

double specular(glm::dvec3 hv, glm::dvec3 nv, double exponent) {
    return std::pow(glm::dot(glm::normalize(hv), glm::normalize(nv)), exponent);
}

}  // namespace

TexturePtr phong_map(const std::vector<uint8_t>& rgb8, int size) {
    return std::make_shared<Texture>(rgb8.data(), size, size, 3, TextureFormat{Wrap::Repeat, true, true});
}

TexturePtr solid_table(const std::vector<uint8_t>& rgb8, int size) {
    return std::make_shared<Texture>(rgb8.data(), size, 1, 3, TextureFormat{Wrap::Repeat, true, false});
}

Draw phong_draw(const examples::PhongAttributes& a, double exponent, TexturePtr kd, TexturePtr ks, const Vertices& v,
                const std::vector<uint32_t>& indices, int width, int height) {
    const Stage s(a, width, height);
    Draw d;
    d.varyings = 11;  // hv (0-2), uv (3-4), nv (5-7), ec (8-10)
    d.indices = indices;
    d.vertices.reserve(v.count);
    d.attributes.reserve(v.count * d.varyings);
    for (size_t i = 0; i < v.count; ++i) {
        const glm::dvec3 pv = s.eye(at3(v, i, v.position));
        d.vertices.push_back(s.window(pv));
        const glm::dvec3 nv = glm::normalize(s.normal_matrix * at3(v, i, v.normal));
        glm::dvec3 lvv, ec, hv;
        s.light(pv, nv, lvv, ec, hv);
        const float* uv = v.data + i * v.stride + v.uv;
        push(d.attributes, {hv});
        d.attributes.insert(d.attributes.end(), {uv[0], uv[1]});
        push(d.attributes, {nv, ec});
    }
    d.shade = [kd, ks, exponent](const Fragment& f) {
        const glm::dvec3 hv(f.v[0], f.v[1], f.v[2]), nv(f.v[5], f.v[6], f.v[7]), ec(f.v[8], f.v[9], f.v[10]);
        const glm::dvec2 uv(f.v[3], f.v[4]), uv_dx(f.dx[3], f.dx[4]), uv_dy(f.dy[3], f.dy[4]);
        const glm::dvec3 kd_u(kd->sample(uv, kd->lambda(uv_dx, uv_dy))), ks_u(ks->sample(uv, ks->lambda(uv_dx, uv_dy)));
        return (kd_u + ks_u * specular(hv, nv, exponent)) * ec;
    };
    return d;
}

Draw solid_texture_draw(const examples::PhongAttributes& a, const examples::MarbleParameters& p, TexturePtr cd,
                        TexturePtr cs, const Vertices& v, const std::vector<uint32_t>& indices, int width, int height,
                        bool band_limit) {
    const Stage s(a, width, height);
    const glm::dmat4 quadric(p.quadric_coefficients.value());
    const double exponent = p.phong_exp.value()[0];
    std::vector<double> alpha;
    for (size_t i = 0; i < p.pnm_alpha.size(); ++i) alpha.push_back(p.pnm_alpha[i].value()[0]);
    Draw d;
    d.varyings = 17;  // ax (0-3), x (4-7), hv (8-10), nv (11-13), ec (14-16)
    d.indices = indices;
    d.vertices.reserve(v.count);
    d.attributes.reserve(v.count * d.varyings);
    for (size_t i = 0; i < v.count; ++i) {
        const glm::dvec3 pm = at3(v, i, v.position), pv = s.eye(pm);
        d.vertices.push_back(s.window(pv));
        const glm::dvec3 nv = glm::normalize(s.normal_matrix * at3(v, i, v.normal));
        glm::dvec3 lvv, ec, hv;
        s.light(pv, nv, lvv, ec, hv);
        const glm::dvec4 x(pm, 1), ax = quadric * x;
        d.attributes.insert(d.attributes.end(), {ax.x, ax.y, ax.z, ax.w, x.x, x.y, x.z, x.w});
        push(d.attributes, {hv, nv, ec});
    }
    d.shade = [cd, cs, exponent, alpha, band_limit](const Fragment& f) {
        auto vec4 = [](const double* q) { return glm::dvec4(q[0], q[1], q[2], q[3]); };
        const glm::dvec4 ax = vec4(f.v), x = vec4(f.v + 4);
        const glm::dvec3 hv(f.v[8], f.v[9], f.v[10]), nv(f.v[11], f.v[12], f.v[13]), ec(f.v[14], f.v[15], f.v[16]);
        // The turbulence band limited by x's footprint (band_limit: SmShader::set_band_limit).
        const double footprint =
            band_limit ? std::sqrt(glm::length(vec4(f.dx + 4)) * glm::length(vec4(f.dy + 4))) : 0.0;
        const double u = glm::dot(x, ax) + turbulence(alpha, x, footprint);
        // du along screen x and y: the quadric's exactly; the turbulence's octave by octave
        // (turbulence_derivative).
        auto du = [&](const double* dv) {
            const glm::dvec4 dax = vec4(dv), dx = vec4(dv + 4);
            return glm::dot(dx, ax) + glm::dot(x, dax) + turbulence_derivative(alpha, x, dx, footprint);
        };
        const glm::dvec2 u_dx(du(f.dx), 0), u_dy(du(f.dy), 0);
        const glm::dvec3 kd(cd->sample1d(u, cd->lambda(u_dx, u_dy))), ks(cs->sample1d(u, cs->lambda(u_dx, u_dy)));
        return (kd + ks * specular(hv, nv, exponent)) * ec;
    };
    return d;
}

Draw brdf_draw(const examples::PhongAttributes& a, std::vector<BrdfMaterial> materials, const Vertices& v,
               const std::vector<uint32_t>& indices, int width, int height) {
    const Stage s(a, width, height);
    const glm::dmat3 linear(s.modelview);  // modelview * a vector
    Draw d;
    d.varyings = 14;  // vvs (0-2), hvs (3-5), lvs (6-8), uv (9-10), ec (11-13)
    d.indices = indices;
    d.vertices.reserve(v.count);
    d.attributes.reserve(v.count * d.varyings);
    for (size_t i = 0; i < v.count; ++i) {
        const glm::dvec3 pv = s.eye(at3(v, i, v.position));
        d.vertices.push_back(s.window(pv));
        const glm::dvec3 t1 = glm::normalize(linear * at3(v, i, v.tangent)),
                         t2 = glm::normalize(linear * at3(v, i, v.bitangent));
        const glm::dvec3 nv = glm::normalize(glm::cross(t1, t2));
        glm::dvec3 lvv, ec, hv;
        s.light(pv, nv, lvv, ec, hv);
        const glm::dvec3 vv = -glm::normalize(pv);
        auto surface = [&](glm::dvec3 w) { return glm::dvec3(glm::dot(w, t1), glm::dot(w, t2), glm::dot(w, nv)); };
        push(d.attributes, {surface(vv), surface(hv), surface(lvv)});
        const float* uv = v.data + i * v.stride + v.uv;
        d.attributes.insert(d.attributes.end(), {uv[0], uv[1]});
        push(d.attributes, {ec});
    }
    d.shade = [materials = std::move(materials)](const Fragment& f) {
        const glm::dvec3 vv(f.v[0], f.v[1], f.v[2]), hv(f.v[3], f.v[4], f.v[5]), lv(f.v[6], f.v[7], f.v[8]);
        const glm::dvec2 uv(f.v[9], f.v[10]), uv_dx(f.dx[9], f.dx[10]), uv_dy(f.dy[9], f.dy[10]);
        const glm::dvec3 ec(f.v[11], f.v[12], f.v[13]);
        glm::dvec3 fc(0);
        for (const BrdfMaterial& m : materials)
            fc += m.map->sample(uv, m.map->lambda(uv_dx, uv_dy)).r * m.alpha * glm::dvec3(m.p->sample(vv)) *
                  glm::dvec3(m.q->sample(hv)) * glm::dvec3(m.p->sample(lv));
        return fc * ec;
    };
    return d;
}

}  // namespace smash::reference

namespace smash::reference {

Draw glass_draw(const examples::PhongAttributes& a, const examples::GlassMaterial& m, const Vertices& v,
                const std::vector<uint32_t>& indices, int width, int height, bool back_faces) {
    const Stage s(a, width, height);
    Draw d;
    d.varyings = 9;  // nv (0-2), vv (3-5), hv (6-8)
    d.indices = indices;
    d.cull_front = back_faces, d.cull_back = !back_faces;
    d.vertices.reserve(v.count);
    d.attributes.reserve(v.count * d.varyings);
    for (size_t i = 0; i < v.count; ++i) {
        const glm::dvec3 pv = s.eye(at3(v, i, v.position));
        d.vertices.push_back(s.window(pv));
        const glm::dvec3 nv = glm::normalize(s.normal_matrix * at3(v, i, v.normal)), vv = -glm::normalize(pv);
        push(d.attributes, {nv, vv, glm::normalize(glm::normalize(s.light_position - pv) + vv)});
    }
    const glm::dvec3 tint = vec3(m.glass_tint.value()), highlight = vec3(m.glass_highlight.value());
    const double f0 = m.glass_f0.value()[0];
    d.shade_over = [tint, highlight, f0](const Fragment& f) {
        const glm::dvec3 n = glm::normalize(glm::dvec3(f.v[0], f.v[1], f.v[2]));
        const glm::dvec3 vv(f.v[3], f.v[4], f.v[5]), hv(f.v[6], f.v[7], f.v[8]);
        const double facing = std::abs(glm::dot(n, glm::normalize(vv)));
        const double fresnel = f0 + (1 - f0) * std::pow(1 - facing, 5);
        const glm::dvec3 c = tint * fresnel + highlight * std::pow(std::max(0.0, glm::dot(n, glm::normalize(hv))),
                                                                   double(examples::glass_exponent));
        return glm::dvec4(c, fresnel);
    };
    return d;
}

}  // namespace smash::reference
