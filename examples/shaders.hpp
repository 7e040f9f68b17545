// The paper's shaders (section 5), shared by the examples, tests and benchmarks. Listings are
// verbatim but for the paper's typos, each fixed where it occurs and named there.
#pragma once

#include <string>

#include <smash/smash.hpp>

namespace smash::examples {

// The attributes the Phong shaders read.
struct PhongAttributes {
    PhongAttributes() = default;
    // The same attributes named prefix + "modelview" ...: a second object's, which shader files
    // (bound by name) can tell from the first's.
    explicit PhongAttributes(const std::string& prefix)
        : modelview((prefix + "modelview").c_str()), perspective((prefix + "perspective").c_str()),
          light_color((prefix + "light_color").c_str()), light_position((prefix + "light_position").c_str()) {}
    SmAttributeAffXform3x4f modelview{"modelview"};
    SmAttributeProjXform4x4f perspective{"perspective"};
    SmAttributeColor3f light_color{"light_color"};
    SmAttributePoint3f light_position{"light_position"};
};

// Section 5.1: the modified Blinn-Phong vertex shader.
inline SmShader phong_vertex_shader(const PhongAttributes& a) {
    const auto& modelview = a.modelview;
    const auto& perspective = a.perspective;
    const auto& light_color = a.light_color;
    const auto& light_position = a.light_position;

    // clang-format off
    SmShader phong0 = SmBeginShader(0, "phong0"); {
        // declare vertex parameters, in order given
        SmInputTexCoord2f ui;    // texture coords
        SmInputNormal3f nm;      // normal vector (MCS)
        SmInputPoint3f pm;       // position (MCS)

        // declare outputs, in order sent
        SmOutputVector3f hv;     // half-vector (VCS)
        SmOutputTexCoord2f uo;   // texture coords
        SmOutputNormal3f nv;     // normal (VCS)
        SmOutputColor3f ec;      // irradiance
        SmOutputPoint4f pd;      // position (HDCS)

        // compute VCS position
        SmRegPoint3f pv = modelview * pm;
        // compute DCS position
        pd = perspective * pv;
        // compute normalized VCS normal
        nv = normalize(nm * inverse(modelview));
        // compute normalized VCS light vector
        SmRegVector3f lvv = light_position - pv;
        SmRegParam1f rsq = 1.0/(lvv|lvv);
        lvv *= sqrt(rsq);
        // compute irradiance
        SmRegParam1f ct = max(0, (nv|lvv));
        ec = light_color * rsq * ct;
        // compute normalized VCS view vector
        SmRegVector3f vv = -normalize(pv);
        // compute normalized VCS half vector
        hv = normalize(lvv + vv);
        // pass through texture coordinates
        uo = ui;
    } SmEndShader();
    // clang-format on
    return phong0;
}

}  // namespace smash::examples

namespace smash::examples {

// Section 5.2: the Phong fragment shader, with texture-mapped kd and ks.
// Colour maps in 8-bit RGBA storage, as the peer scene's GL_RGBA8 textures (one gather per texel).
struct PhongMaterial {
    SmTexture2D<3> phong_kd{"phong_kd",
                            SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8)};
    SmTexture2D<3> phong_ks{"phong_ks",
                            SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8)};
    SmAttributeParam1f phong_exp{"phong_exp"};
};

inline SmShader phong_fragment_shader(const PhongMaterial& m) {
    const auto& phong_kd = m.phong_kd;
    const auto& phong_ks = m.phong_ks;
    const auto& phong_exp = m.phong_exp;

    // clang-format off
    SmShader phong1 = SmBeginShader(1, "phong1"); {
        // declare inputs, in order given
        SmInputVector3f hv;           // half-vector (VCS)
        SmInputTexCoord2f u;          // texture coordinates
        SmInputNormal3f nv;           // normal (VCS)
        SmInputColor3f ec;            // irradiance
        SmInputParam1f pdz;           // fragment depth (DCS)
        SmInputParam2us pdxy;         // fragment 2D position (DCS)

        // declare outputs, in order sent
        SmOutputColor3f fc;           // final fragment color
        SmOutputParam1f fpdz;         // final fragment depth
        SmOutputParam2us fpdxy;       // final fragment 2D position

        // compute texture-mapped diffuse lobe
        fc = phong_kd[u];
        // compute texture-mapped specular lobe
        fc += phong_ks[u]
              * pow((normalize(hv) | normalize(nv)), phong_exp);
        // multiply lighting model by irradiance
        fc *= ec;
        // pass through depth and position
        fpdz = pdz;
        fpdxy = pdxy;
    } SmEndShader();
    // clang-format on
    return phong1;
}

// Section 6: separable BRDFs with material mapping, M materials.
struct BrdfMaterials {
    // The factors are read at level 0 (bilinear, clamped per face), as they were fitted.
    explicit BrdfMaterials(int m)
        : M(m), hf_mat(m, {}, "hf_mat"), hf_p(m, SmSampler::with(Wrap::Clamp, Filter::Linear, MipFilter::None), "hf_p"),
          hf_q(m, SmSampler::with(Wrap::Clamp, Filter::Linear, MipFilter::None), "hf_q"), hf_alpha(m, "hf_alpha") {}
    int M;
    SmTextureArray<SmTexture2D<1>> hf_mat;  // material map t_m(u)
    SmTextureArray<SmTextureCube<3>> hf_p;  // factor p_m(w), a cube map
    SmTextureArray<SmTextureCube<3>> hf_q;  // factor q_m(h), a cube map
    SmAttributeArrayParam1f hf_alpha;       // normalisation alpha_m
};

// Section 6.1 (typos fixed: vvv -> vv, hvv -> hv).
inline SmShader brdf_vertex_shader(const PhongAttributes& a) {
    const auto& modelview = a.modelview;
    const auto& perspective = a.perspective;
    const auto& light_color = a.light_color;
    const auto& light_position = a.light_position;

    // clang-format off
    SmShader hf0 = SmBeginShader(0, "hf0"); {
        // declare vertex parameters, in order given
        SmInputTexCoord2f ui; // texture coords
        SmInputVector3f t1; // primary tangent
        SmInputVector3f t2; // secondary tangent
        SmInputPoint3f pm; // position (MCS)

        // declare output parameters, in order given
        SmOutputVector3f vvs; // view-vector (SCS)
        SmOutputVector3f hvs; // half-vector (SCS)
        SmOutputVector3f lvs; // light-vector (SCS)
        SmOutputTexCoord2f uo; // texture coords
        SmOutputColor3f ec; // irradiance
        SmOutputPoint4f pd; // position (HDCS)

        // compute VCS position
        SmRegPoint3f pv = modelview * pm;
        // compute DCS position
        pd = perspective * pv;
        // transform and normalize tangents
        t1 = normalize(modelview * t1);
        t2 = normalize(modelview * t2);
        // compute normal via a cross product
        SmRegNormal3f nv = normalize(t1 & t2);
        // compute normalized VCS light vector
        SmRegVector3f lvv = light_position - pv;
        SmRegParam1f rsq = 1.0/(lvv|lvv);
        lvv *= sqrt(rsq);
        // compute irradiance
        SmRegParam1f ct = max(0, (nv|lvv));
        ec = light_color * rsq * ct;
        // compute normalized VCS view vector
        SmRegVector3f vv = -normalize(pv);
        // compute normalized VCS half vector
        SmRegVector3f hv = norm(lvv + vv);
        // project BRDF parameters onto SCS
        vvs = SmRegVector3f((vv|t1), (vv|t2), (vv|nv));
        hvs = SmRegVector3f((hv|t1), (hv|t2), (hv|nv));
        lvs = SmRegVector3f((lvv|t1), (lvv|t2), (lvv|nv));
        // pass through texture coordinates
        uo = ui;
    } SmEndShader();
    // clang-format on
    return hf0;
}

// Section 6.2: the host loop over materials unrolls into one straight-line shader.
inline SmShader brdf_fragment_shader(const BrdfMaterials& b) {
    const int M = b.M;
    const auto& hf_mat = b.hf_mat;
    const auto& hf_p = b.hf_p;
    const auto& hf_q = b.hf_q;
    const auto& hf_alpha = b.hf_alpha;

    // clang-format off
    SmShader hf1 = SmBeginShader(1, "hf1"); {
        // declare parameters, in order given
        SmInputVector3f vv;      // view-vector (SCS)
        SmInputVector3f hv;      // half-vector (SCS)
        SmInputVector3f lv;      // light-vector (SCS)
        SmInputTexCoord2f u;     // texture coordinates
        SmInputColor3f ec;       // irradiance
        SmInputParam1f pdz;      // fragment depth (DCS)
        SmInputParam2us pdxy;    // fragment position (DCS)

        // declare outputs, in order sent
        SmOutputColor3f fc;      // fragment color
        SmOutputParam1f fpdz;    // fragment depth
        SmOutputParam2us fpdxy;  // fragment position

        // initialize total reflectance
        fc = SmColor3f(0.0, 0.0, 0.0);
        // sum up contribution from each material
        for (int m = 0; m < M; m++) {
            fc += hf_mat[m][u] * hf_alpha[m]
                * hf_p[m][vv] * hf_q[m][hv] * hf_p[m][lv];
        }
        // multiply by irradiance
        fc *= ec;
        // pass through fragment position and depth
        fpdz = pdz;
        fpdxy = pdxy;
    } SmEndShader();
    // clang-format on
    return hf1;
}

// Section 7: Hart et al.'s parameterised solid texture.
struct MarbleParameters {
    SmAttributeMatrix4x4f quadric_coefficients{"quadric_coefficients"};
    SmAttributeArrayParam1f pnm_alpha{4, "pnm_alpha"};
    SmTexture1D<3> pnm_cd{"pnm_cd"};
    SmTexture1D<3> pnm_cs{"pnm_cs"};
    SmAttributeParam1f phong_exp{"phong_exp"};
};

// Section 7.1 (the undeclared `uo = ui;` dropped).
inline SmShader marble_vertex_shader(const PhongAttributes& a, const MarbleParameters& mp) {
    const auto& modelview = a.modelview;
    const auto& perspective = a.perspective;
    const auto& light_color = a.light_color;
    const auto& light_position = a.light_position;
    const auto& quadric_coefficients = mp.quadric_coefficients;

    // clang-format off
    SmShader pnm0 = SmBeginShader(0, "pnm0"); {
        // declare vertex parameters, in order given
        SmInputNormal3f nm; // normal vector (MCS)
        SmInputPoint3f pm; // position (MCS)

        // declare outputs, in order sent
        SmOutputPoint4f ax; // coeffs x MCS position
        SmOutputPoint4f x; // position (MCS)
        SmOutputVector3f hv; // half-vector (VCS)
        SmOutputVector3f nv; // normal (VCS)
        SmOutputColor3f ec; // irradiance
        SmOutputPoint4f pd; // position (HDCS)

        // transform position
        SmRegPoint3f pv = modelview * pm;
        pd = perspective * pv;
        // transform normal
        nv = normalize(nm * inverse(modelview));
        // compute normalized VCS light vector
        SmRegVector3f lvv = light_position - pv;
        SmRegParam1f rsq = 1.0/(lvv|lvv);
        lvv *= sqrt(rsq);
        // compute irradiance
        SmRegParam1f ct = max(0, (nv|lvv));
        ec = light_color * rsq * ct;
        // compute normalized VCS view vector
        SmRegVector3f vv = -normalize(pv);
        // compute normalized VCS half vector
        hv = norm(lvv + vv);

        // projectively normalize position
        x = projnorm(pm);
        // compute half of quadric
        ax = quadric_coefficients * x;
    } SmEndShader();
    // clang-format on
    return pnm0;
}

// Section 7.2.
inline SmShader marble_fragment_shader(const MarbleParameters& mp) {
    const auto& pnm_alpha = mp.pnm_alpha;
    const auto& pnm_cd = mp.pnm_cd;
    const auto& pnm_cs = mp.pnm_cs;
    const auto& phong_exp = mp.phong_exp;

    // clang-format off
    SmShader pnm1 = SmBeginShader(1, "pnm1"); {
        // declare parameters, in order given
        SmInputPoint4f ax; // coeffs x MCS position
        SmInputPoint4f x; // position (MCS)
        SmInputVector3f hv; // half-vector (VCS)
        SmInputVector3f nv; // normal (VCS)
        SmInputColor3f ec; // irradiance
        SmInputParam1f pdz; // fragment depth (DCS)
        SmInputParam2us pdxy; // fragment 2D position (DCS)

        // declare outputs, in order sent
        SmOutputColor3f fc; // fragment color
        SmOutputParam1f fpdz; // final fragment depth
        SmOutputParam2us fpdxy; // fragment 2D position

        // compute texture coordinates
        SmRegTexCoord1f u = (x|ax) + turbulence(pnm_alpha, x);
        // compute diffuse and specular colors
        SmRegColor3f kd = pnm_cd[u];
        SmRegColor3f ks = pnm_cs[u];
        // compute Blinn-Phong lighting model
        fc += kd;
        fc += ks * pow((normalize(hv)|normalize(nv)), phong_exp);
        // multiply by irradiance
        fc *= ec;
        // pass through fragment depth and position
        fpdz = pdz;
        fpdxy = pdxy;
    } SmEndShader();
    // clang-format on
    return pnm1;
}

}  // namespace smash::examples
