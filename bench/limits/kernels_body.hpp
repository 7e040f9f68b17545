// The loops of bench/limits written once against GCC vector types of W lanes (VF float, VI
// int32): included by kernels_avx512.cpp (W = 16) and kernels_avx2.cpp (W = 8), each of which first
// defines, with its own intrinsics, gather, gatherf, floor_f, rsqrt_approx, store_pixels and
// stream_store. Nothing here calls the standard library, so no inline code of another instruction
// set can be shared between the copies.
//
// The arithmetic follows docs/peer-scene.md's shaders; what is simplified, and why each is still a
// lower bound of the frame's work, is in bench/limits/README.md ("What the loops compute").

// 1 / sqrt(x): the instruction's estimate and one Newton step (about 23 bits).
static inline VF rsqrt_nr(VF x) {
    const VF y = rsqrt_approx(x);
    return y * (1.5f - 0.5f * x * y * y);
}
static inline VF max_f(VF a, VF b) { return a > b ? a : b; }
static inline VF min_f(VF a, VF b) { return a < b ? a : b; }
static inline VI to_int(VF x) { return __builtin_convertvector(x, VI); }  // truncates
static inline VF to_float(VI x) { return __builtin_convertvector(x, VF); }
static inline VF abs_f(VF x) { return (VF)((VI)x & 0x7fffffff); }
static inline VF load(const float* p) {
    VF v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
static inline void store(float* p, VF v) { __builtin_memcpy(p, &v, sizeof v); }
static inline VF lerp(VF a, VF b, VF t) { return a + t * (b - a); }

// log2(x) for x > 0: exponent plus a cubic in the mantissa (error < 0.003: the LOD's).
static inline VF log2_approx(VF x) {
    const VI bits = (VI)x;
    const VF e = to_float(((bits >> 23) & 255) - 127);
    const VF m = (VF)((bits & 0x7fffff) | 0x3f800000) - 1.0f;
    return e + m * (1.4425449f + m * (-0.7181452f + m * 0.2760162f));
}

// c^40 for c in [0, 1] by squaring: c^32 * c^8.
static inline VF pow40(VF c) {
    const VF c2 = c * c, c4 = c2 * c2, c8 = c4 * c4, c16 = c8 * c8, c32 = c16 * c16;
    return c32 * c8;
}

struct Rgb {
    VF r, g, b;
};

// Adds weight * (the RGB of RGBA8 words w) / 255 to acc (weight already holds the 1 / 255).
static inline void add_texels(VI w, VF weight, Rgb& acc) {
    acc.r += to_float(w & 255) * weight;
    acc.g += to_float((w >> 8) & 255) * weight;
    acc.b += to_float((w >> 16) & 255) * weight;
}

// GL_LINEAR_MIPMAP_LINEAR with GL_REPEAT on both 256x256 textures at (u, v), level lambda
// (clamped to [0, 8]; below 0 that is GL_LINEAR magnification of level 0): the same coordinates,
// weights and texel addresses serve kd and ks.
static inline void trilinear2(const FragmentJob& j, VF u, VF v, VF lambda, Rgb& kd, Rgb& ks) {
    lambda = min_f(max_f(lambda, VF{} + 0.0f), VF{} + 8.0f);
    const VI l0 = to_int(lambda);
    const VF f = lambda - to_float(l0);
    const VI l1 = l0 + ((l0 < 8) & 1);
    kd = Rgb{VF{}, VF{}, VF{}};
    ks = kd;
    for (int k = 0; k < 2; ++k) {
        const VI level = k ? l1 : l0;
        const VF level_weight = (k ? f : 1.0f - f) * (1.0f / 255);
        const VI size_log2 = 8 - level, mask = ((VI{} + 1) << size_log2) - 1;
        const VF size = to_float(mask + 1);
        const VF s = u * size - 0.5f, t = v * size - 0.5f;
        const VF sf = floor_f(s), tf = floor_f(t);
        const VF fx = s - sf, fy = t - tf;
        const VI x0 = to_int(sf) & mask, y0 = to_int(tf) & mask;
        const VI x1 = (x0 + 1) & mask, y1 = (y0 + 1) & mask;
        const VI base = gather(j.level_offset, level);
        const VI row0 = base + (y0 << size_log2), row1 = base + (y1 << size_log2);
        const VI i00 = row0 + x0, i01 = row0 + x1, i10 = row1 + x0, i11 = row1 + x1;
        const VF wy0 = (1.0f - fy) * level_weight, wy1 = fy * level_weight;
        const VF w00 = (1.0f - fx) * wy0, w01 = fx * wy0, w10 = (1.0f - fx) * wy1, w11 = fx * wy1;
        const int32_t* kd_t = (const int32_t*)j.kd_texels;
        const int32_t* ks_t = (const int32_t*)j.ks_texels;
        add_texels(gather(kd_t, i00), w00, kd);
        add_texels(gather(kd_t, i01), w01, kd);
        add_texels(gather(kd_t, i10), w10, kd);
        add_texels(gather(kd_t, i11), w11, kd);
        add_texels(gather(ks_t, i00), w00, ks);
        add_texels(gather(ks_t, i01), w01, ks);
        add_texels(gather(ks_t, i10), w10, ks);
        add_texels(gather(ks_t, i11), w11, ks);
    }
}

// max(dot(normalize(hv), normalize(nv)), 0)^40, the scenes' specular term.
static inline VF specular(const float* in) {
    const VF nx = load(in + nv_x * W), ny = load(in + nv_y * W), nz = load(in + nv_z * W);
    const VF hx = load(in + hv_x * W), hy = load(in + hv_y * W), hz = load(in + hv_z * W);
    const VF inv = rsqrt_nr(nx * nx + ny * ny + nz * nz) * rsqrt_nr(hx * hx + hy * hy + hz * hz);
    return pow40(max_f((hx * nx + hy * ny + hz * nz) * inv, VF{}));
}

static void phong_loop(const FragmentJob& j) {
    for (int64_t s = j.begin; s < j.end; ++s) {
        const float* in = j.inputs + s * (input_count * W);
        const VF spec = specular(in);
        const VF lambda = 0.5f * log2_approx(load(in + in_rho2 * W));
        Rgb kd, ks;
        trilinear2(j, load(in + in_u * W), load(in + in_v * W), lambda, kd, ks);
        const VF er = load(in + ec_r * W), eg = load(in + ec_g * W), eb = load(in + ec_b * W);
        store_pixels(j.fb, j.pixel[s], j.mask[s], (kd.r + ks.r * spec) * er, (kd.g + ks.g * spec) * eg,
                     (kd.b + ks.b * spec) * eb, VF{} + 1.0f, load(in + in_z * W));
    }
}

// Perlin's improved noise (2002), his doubled permutation table: no index needs & 255.
static inline VF fade(VF t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
static inline VF grad(VI h, VF x, VF y, VF z) {
    h &= 15;
    const VF u = h < 8 ? x : y;
    const VF v = h < 4 ? y : ((h == 12) | (h == 14)) ? x : z;
    return (VF)((VI)u ^ ((h & 1) << 31)) + (VF)((VI)v ^ ((h & 2) << 30));
}
static inline VF noise(const int32_t* perm, VF px, VF py, VF pz) {
    const VF fx = floor_f(px), fy = floor_f(py), fz = floor_f(pz);
    const VI X = to_int(fx) & 255, Y = to_int(fy) & 255, Z = to_int(fz) & 255;
    const VF x = px - fx, y = py - fy, z = pz - fz;
    const VF u = fade(x), v = fade(y), w = fade(z);
    const VI A = gather(perm, X) + Y, AA = gather(perm, A) + Z, AB = gather(perm, A + 1) + Z;
    const VI B = gather(perm, X + 1) + Y, BA = gather(perm, B) + Z, BB = gather(perm, B + 1) + Z;
    const VF x1 = x - 1.0f, y1 = y - 1.0f, z1 = z - 1.0f;
    return lerp(lerp(lerp(grad(gather(perm, AA), x, y, z), grad(gather(perm, BA), x1, y, z), u),
                     lerp(grad(gather(perm, AB), x, y1, z), grad(gather(perm, BB), x1, y1, z), u), v),
                lerp(lerp(grad(gather(perm, AA + 1), x, y, z1), grad(gather(perm, BA + 1), x1, y, z1), u),
                     lerp(grad(gather(perm, AB + 1), x, y1, z1), grad(gather(perm, BB + 1), x1, y1, z1), u), v),
                w);
}

// A 256-texel RGBA8 table with GL_LINEAR and GL_REPEAT at coordinate u (no MIP levels).
static inline Rgb linear1d(const uint32_t* table, VF u) {
    const VF s = u * 256.0f - 0.5f, sf = floor_f(s), f = (s - sf) * (1.0f / 255);
    const VI i0 = to_int(sf) & 255, i1 = (i0 + 1) & 255;
    Rgb c{VF{}, VF{}, VF{}};
    add_texels(gather((const int32_t*)table, i0), (1.0f / 255) - f, c);
    add_texels(gather((const int32_t*)table, i1), f, c);
    return c;
}

static void marble_loop(const FragmentJob& j) {
    const float* a = j.marble_a;
    for (int64_t s = j.begin; s < j.end; ++s) {
        const float* in = j.inputs + s * (input_count * W);
        const VF x = load(in + in_xm_x * W) * j.marble_scale, y = load(in + in_xm_y * W) * j.marble_scale,
                 z = load(in + in_xm_z * W) * j.marble_scale;
        // dot(x, A x) for the symmetric A.
        VF u = a[0] * x * x + a[1] * y * y + a[2] * z * z + 2.0f * (a[3] * x * y + a[4] * x * z + a[5] * y * z);
        float amplitude = 1, frequency = 1;
        for (int octave = 0; octave < 4; ++octave) {  // turbulence: sum 0.5^i |noise(2^i x)|
            u += amplitude * abs_f(noise(j.perm512, frequency * x, frequency * y, frequency * z));
            amplitude *= 0.5f;
            frequency *= 2.0f;
        }
        const Rgb kd = linear1d(j.kd_tab, u), ks = linear1d(j.ks_tab, u);
        const VF spec = specular(in);
        const VF er = load(in + ec_r * W), eg = load(in + ec_g * W), eb = load(in + ec_b * W);
        store_pixels(j.fb, j.pixel[s], j.mask[s], (kd.r + ks.r * spec) * er, (kd.g + ks.g * spec) * eg,
                     (kd.b + ks.b * spec) * eb, VF{} + 1.0f, load(in + in_z * W));
    }
}

static void stream_loop(const FragmentJob& j) {
    for (int64_t s = j.begin; s < j.end; ++s) {
        const float* in = j.inputs + s * (input_count * W);
        VF sum = load(in);
        for (int k = 1; k < in_z; ++k) sum += load(in + k * W);
        store_pixels(j.fb, j.pixel[s], j.mask[s], sum, sum, sum, VF{} + 1.0f, load(in + in_z * W));
    }
}

static void clear_loop(const ClearJob& c) {
    const int64_t w = c.fb.width;
    // Rows of RGBA32F are 16 * width bytes and of depth 4 * width: with width a multiple of W every
    // row starts aligned to the vector (the buffers are 64-byte aligned).
    float* colour = c.fb.colour + c.row_begin * w * 4;
    const int64_t n_colour = (c.row_end - c.row_begin) * w * 4;
    VF pattern;
    for (int l = 0; l < W; ++l) pattern[l] = c.colour[l & 3];
    int64_t i = 0;
    for (; i + W <= n_colour; i += W) stream_store(colour + i, pattern);
    for (; i < n_colour; ++i) colour[i] = c.colour[i & 3];
    float* depth = c.fb.depth + c.row_begin * w;
    const int64_t n_depth = (c.row_end - c.row_begin) * w;
    const VF d = VF{} + c.depth;
    for (i = 0; i + W <= n_depth; i += W) stream_store(depth + i, d);
    for (; i < n_depth; ++i) depth[i] = c.depth;
    stream_fence();
}

static void vertex_loop(const VertexJob& j) {
    const float* m = j.modelview;
    const float* p = j.perspective;
    const float* nm = j.normal_matrix;
    VI lane;
    for (int l = 0; l < W; ++l) lane[l] = l;
    for (int64_t i = j.begin; i < j.end; i += W) {
        VI idx = int32_t(i) + lane;
        const VI last = VI{} + int32_t(j.count - 1);
        idx = idx < last ? idx : last;  // the last step repeats the last vertex
        const VI at = idx * 8;
        const VF px = gatherf(j.vertices, at), py = gatherf(j.vertices, at + 1), pz = gatherf(j.vertices, at + 2);
        const VF mx = gatherf(j.vertices, at + 3), my = gatherf(j.vertices, at + 4), mz = gatherf(j.vertices, at + 5);
        const VF tu = gatherf(j.vertices, at + 6), tv = gatherf(j.vertices, at + 7);
        // pv = modelview * (pm, 1); pd = perspective * (pv, 1).
        const VF vx = m[0] * px + m[4] * py + m[8] * pz + m[12];
        const VF vy = m[1] * px + m[5] * py + m[9] * pz + m[13];
        const VF vz = m[2] * px + m[6] * py + m[10] * pz + m[14];
        VF out[vertex_output_count];
        for (int r = 0; r < 4; ++r) out[r] = p[r] * vx + p[4 + r] * vy + p[8 + r] * vz + p[12 + r];
        // nv = normalize(normal_matrix * nm)
        VF nx = nm[0] * mx + nm[3] * my + nm[6] * mz, ny = nm[1] * mx + nm[4] * my + nm[7] * mz,
           nz = nm[2] * mx + nm[5] * my + nm[8] * mz;
        const VF inv_n = rsqrt_nr(nx * nx + ny * ny + nz * nz);
        nx *= inv_n, ny *= inv_n, nz *= inv_n;
        // lvv = light - pv; rsq = 1 / |lvv|^2; lvv /= |lvv|; ec = colour * rsq * max(0, nv . lvv)
        VF lx = j.light_position[0] - vx, ly = j.light_position[1] - vy, lz = j.light_position[2] - vz;
        const VF inv_l = rsqrt_nr(lx * lx + ly * ly + lz * lz);
        const VF rsq = inv_l * inv_l;
        lx *= inv_l, ly *= inv_l, lz *= inv_l;
        const VF lit = rsq * max_f(nx * lx + ny * ly + nz * lz, VF{});
        // hv = normalize(lvv - normalize(pv))
        const VF inv_v = rsqrt_nr(vx * vx + vy * vy + vz * vz);
        const VF hx = lx - vx * inv_v, hy = ly - vy * inv_v, hz = lz - vz * inv_v;
        const VF inv_h = rsqrt_nr(hx * hx + hy * hy + hz * hz);
        out[4] = nx, out[5] = ny, out[6] = nz;
        out[7] = hx * inv_h, out[8] = hy * inv_h, out[9] = hz * inv_h;
        out[10] = j.light_color[0] * lit, out[11] = j.light_color[1] * lit, out[12] = j.light_color[2] * lit;
        out[13] = tu, out[14] = tv;
        for (int k = 0; k < vertex_output_count; ++k) store(j.out + k * j.stride + i, out[k]);
    }
}

static const Kernels kernels_table = {kernels_name, W, clear_loop, vertex_loop, phong_loop, marble_loop, stream_loop};
