// The loops of bench/limits written once against GCC vector types of W lanes (VF float, VI
// int32): included by kernels_avx512.cpp (W = 16) and kernels_avx2.cpp (W = 8), each of which first
// defines, with its own intrinsics, gather, gatherf, gather_pair, gather_where, any_lane,
// perm_pair, floor_f, rsqrt_approx, store_pixels, stream_store and stream_fence. Nothing here
// calls the standard library, so no inline code of another instruction set can be shared between
// the copies.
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

// One level of both 256x256 textures, bilinear with GL_REPEAT at (u, v), each lane's level
// `level` (0 to 8, its first texel at `base`) weighted by level_weight, added to kd and ks. The two texels of a row are
// neighbours but where repeat wraps x round the edge: one 64-bit gather reads both (the texel
// arrays keep a word after their last texel), and lanes that wrap take a single gather for the
// second, in a block entered only when some lane needs it. The same addresses serve kd and ks.
static inline void bilinear2(const FragmentJob& j, VF u, VF v, VI level, VI base, VF level_weight, Rgb& kd, Rgb& ks) {
    const VI size_log2 = 8 - level, mask = ((VI{} + 1) << size_log2) - 1;
    const VF size = to_float(mask + 1);
    const VF s = u * size - 0.5f, t = v * size - 0.5f;
    const VF sf = floor_f(s), tf = floor_f(t);
    const VF fx = s - sf, fy = t - tf;
    const VI x0 = to_int(sf) & mask, y0 = to_int(tf) & mask, x1 = (x0 + 1) & mask, y1 = (y0 + 1) & mask;
    const VI wraps = x0 == mask;
    const VI row[2] = {base + (y0 << size_log2), base + (y1 << size_log2)};
    const VF wy[2] = {(1.0f - fy) * level_weight, fy * level_weight};
    const int32_t* textures[2] = {(const int32_t*)j.kd_texels, (const int32_t*)j.ks_texels};
    Rgb* out[2] = {&kd, &ks};
    for (int tex = 0; tex < 2; ++tex)
        for (int r = 0; r < 2; ++r) {
            VI left, right;
            gather_pair(textures[tex], row[r] + x0, left, right);
            if (any_lane(wraps)) right = gather_where(right, wraps, textures[tex], row[r] + x1);
            add_texels(left, (1.0f - fx) * wy[r], *out[tex]);
            add_texels(right, fx * wy[r], *out[tex]);
        }
}

// GL_LINEAR_MIPMAP_LINEAR on both textures at (u, v), the level from rho2 (the larger squared
// derivative length in level-0 texels): lambda = log2(rho2) / 2 clamped to [0, 8]. A step whose
// lanes are all magnified (rho2 <= 1: GL_LINEAR on level 0) reads level 0 alone and takes no log2;
// the second level is read only where some lane weights it.
static inline void trilinear2(const FragmentJob& j, VF u, VF v, VF rho2, Rgb& kd, Rgb& ks) {
    kd = Rgb{VF{}, VF{}, VF{}};
    ks = kd;
    const VF one_255 = VF{} + 1.0f / 255;
    if (!any_lane(rho2 > 1.0f)) return bilinear2(j, u, v, VI{}, VI{}, one_255, kd, ks);
    const VF lambda = min_f(max_f(0.5f * log2_approx(rho2), VF{}), VF{} + 8.0f);
    const VI l0 = to_int(lambda);
    const VF f = lambda - to_float(l0);
    bilinear2(j, u, v, l0, gather(j.level_offset, l0), (1.0f - f) * one_255, kd, ks);
    if (any_lane(f > 0.0f)) {
        const VI l1 = l0 + ((l0 < 8) & 1);
        bilinear2(j, u, v, l1, gather(j.level_offset, l1), f * one_255, kd, ks);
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
        Rgb kd, ks;
        trilinear2(j, load(in + in_u * W), load(in + in_v * W), load(in + in_rho2 * W), kd, ks);
        const VF er = load(in + ec_r * W), eg = load(in + ec_g * W), eb = load(in + ec_b * W);
        store_pixels(j.fb, j.pixel[s], j.mask[s], (kd.r + ks.r * spec) * er, (kd.g + ks.g * spec) * eg,
                     (kd.b + ks.b * spec) * eb, VF{} + 1.0f, load(in + in_z * W));
    }
}

// Perlin's improved noise (2002); perm_pair reads his doubled table (or the 256 entries by i & 255).
static inline VF fade(VF t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
static inline VF grad(VI h, VF x, VF y, VF z) {
    h &= 15;
    const VF u = h < 8 ? x : y;
    const VF v = h < 4 ? y : ((h == 12) | (h == 14)) ? x : z;
    return (VF)((VI)u ^ ((h & 1) << 31)) + (VF)((VI)v ^ ((h & 2) << 30));
}
static inline VF noise(const FragmentJob& j, VF px, VF py, VF pz) {
    const VF fx = floor_f(px), fy = floor_f(py), fz = floor_f(pz);
    const VI X = to_int(fx) & 255, Y = to_int(fy) & 255, Z = to_int(fz) & 255;
    const VF x = px - fx, y = py - fy, z = pz - fz;
    const VF u = fade(x), v = fade(y), w = fade(z);
    // p[h] and p[h + 1] are read together (perm_pair): 7 pair lookups for the 14 entries.
    VI pX, pX1, pA, pA1, pB, pB1, hAA, hAA1, hAB, hAB1, hBA, hBA1, hBB, hBB1;
    perm_pair(j, X, pX, pX1);
    const VI A = pX + Y, B = pX1 + Y;
    perm_pair(j, A, pA, pA1);
    perm_pair(j, B, pB, pB1);
    perm_pair(j, pA + Z, hAA, hAA1);   // AA = p[A] + Z
    perm_pair(j, pA1 + Z, hAB, hAB1);  // AB = p[A + 1] + Z
    perm_pair(j, pB + Z, hBA, hBA1);
    perm_pair(j, pB1 + Z, hBB, hBB1);
    const VF x1 = x - 1.0f, y1 = y - 1.0f, z1 = z - 1.0f;
    return lerp(
        lerp(lerp(grad(hAA, x, y, z), grad(hBA, x1, y, z), u), lerp(grad(hAB, x, y1, z), grad(hBB, x1, y1, z), u), v),
        lerp(lerp(grad(hAA1, x, y, z1), grad(hBA1, x1, y, z1), u),
             lerp(grad(hAB1, x, y1, z1), grad(hBB1, x1, y1, z1), u), v),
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
            u += amplitude * abs_f(noise(j, frequency * x, frequency * y, frequency * z));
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
