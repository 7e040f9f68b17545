#include "smash/frontend/texture.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "capture_state.hpp"
#include "smash/error.hpp"
#include "smash/huge_pages.hpp"

namespace smash {

double srgb_to_linear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

}  // namespace smash

namespace smash::detail {

namespace {

// The bytes of every upload still alive (held by its texture or by a uniform snapshot).
std::atomic<size_t> g_upload_bytes{0};

// Memory for the smaller uploads: fresh 2 MiB huge-page slabs (FreshArray) that uploads are carved
// from in turn, so that several take one page fault where each took one per 4 KiB (a 256^2 RGBA8
// chain, 350 KB, took 87 of them: 13 us each on the VMs smash is measured on). A slab is freed
// with the last upload carved from it, and its room is not reused meanwhile: a slab still holding
// one live upload keeps its 2 MiB. Uploads over slab_limit get memory of their own.
struct Slab {
    static constexpr size_t bytes = size_t(2) << 20, slab_limit = bytes / 4;
    FreshArray<std::byte> memory{bytes};
    size_t used = 0;
};

struct SlabCursor {
    std::mutex mutex;
    std::weak_ptr<Slab> current;  // the slab new uploads are carved from, while any upload holds it
};

SlabCursor& slab_cursor() {
    static SlabCursor c;
    return c;
}

// `bytes` (at most Slab::slab_limit) of zero bytes, 64-byte aligned, and the slab they are in.
std::pair<std::shared_ptr<Slab>, std::byte*> carve(size_t bytes) {
    SlabCursor& c = slab_cursor();
    std::lock_guard lock(c.mutex);
    std::shared_ptr<Slab> slab = c.current.lock();
    const size_t room = (bytes + 63) & ~size_t(63);
    if (!slab || slab->used + room > Slab::bytes) {
        slab = std::make_shared<Slab>();
        c.current = slab;
    }
    std::byte* p = slab->memory.data() + slab->used;  // never handed out before: still zero
    slab->used += room;
    return {std::move(slab), p};
}

// One upload: every level's texels (RGBA fp32, or packed RGBA8 for Unorm8 textures) and the
// descriptor kernels read. Owned by its texture while it is the current one and by every uniform
// snapshot whose words hold its descriptor's address (ShaderKernel::uniforms): freed with the
// last of them.
struct Storage {
    std::shared_ptr<Slab> slab;    // where the texels were carved from (a small upload), or
    std::vector<float> texels;     // the texels of a large Float32 upload
    std::vector<uint32_t> packed;  // or of a large Unorm8 upload
    ir::TextureData data;
    size_t room = 0;   // the texels' bytes
    size_t bytes = 0;  // counted in g_upload_bytes once the upload is complete

    Storage() = default;
    Storage(const Storage&) = delete;
    Storage& operator=(const Storage&) = delete;
    ~Storage() { g_upload_bytes -= bytes; }

    // n zero elements for the texels, touched by nobody yet: from a slab when small, else `large`
    // (the whole room at once, huge pages advised).
    template <class T>
    T* zeroed(size_t n, std::vector<T>& large) {
        room = n * sizeof(T);
        if (room <= Slab::slab_limit) {
            auto [from, p] = carve(room);
            slab = std::move(from);
            return reinterpret_cast<T*>(p);
        }
        reserve_huge(large, n);
        large.assign(n, T(0));
        return large.data();
    }
};

struct Entry {
    ir::TextureKind kind;
    int channels;
    SmSampler sampler;
    std::string name;
    // The latest upload. Earlier ones live on only in the uniform snapshots that hold them.
    std::shared_ptr<const Storage> current;
};

using Registry = IdRegistry<Entry>;

Registry& registry() {
    static Registry r;
    return r;
}

// The MIP chain's shape: level k + 1 is max(1, size / 2) per axis (a cube's faces stay 6), down to
// 1 x 1 x 1 (level 0 alone without MIP maps). Returns the texel count of every level together.
size_t plan_levels(ir::TextureData& d, ir::TextureKind kind, int w, int h, int z, bool mipmapped) {
    const bool cube = kind == ir::TextureKind::Cube;
    d.levels = 1;
    d.width[0] = w, d.height[0] = h, d.depth[0] = z, d.offset[0] = 0;
    size_t total = static_cast<size_t>(w) * h * z;
    while (mipmapped && d.levels < ir::max_levels && !(w == 1 && h == 1 && (cube || z == 1))) {
        w = std::max(1, w / 2), h = std::max(1, h / 2), z = cube ? z : std::max(1, z / 2);
        const int l = d.levels++;
        d.width[l] = w, d.height[l] = h, d.depth[l] = z, d.offset[l] = static_cast<int32_t>(total);
        total += static_cast<size_t>(w) * h * z;
    }
    return total;
}

// Levels 1.. from level 0: each texel the box average (in double) of the 2 texels per axis below
// it (1 along a size-1 axis; an odd size drops its last texel), as docs/peer-scene.md's textures
// require. read(i, c) is channel c of texel i (an index over the whole chain), store(i, c, v)
// sets it.
template <class Read, class Store>
void build_mips(const ir::TextureData& d, ir::TextureKind kind, int channels, Read read, Store store) {
    const bool cube = kind == ir::TextureKind::Cube;
    for (int l = 1; l < d.levels; ++l) {
        const int w = d.width[l - 1], h = d.height[l - 1], z = d.depth[l - 1];
        const int nw = d.width[l], nh = d.height[l], nz = d.depth[l];
        const int sx = w > 1 ? 2 : 1, sy = h > 1 ? 2 : 1, sz = !cube && z > 1 ? 2 : 1;
        const size_t src = static_cast<size_t>(d.offset[l - 1]), dst = static_cast<size_t>(d.offset[l]);
        const float norm = 1.0f / static_cast<float>(sx * sy * sz);
        for (int k = 0; k < nz; ++k)
            for (int y = 0; y < nh; ++y)
                for (int x = 0; x < nw; ++x)
                    for (int c = 0; c < channels; ++c) {
                        double sum = 0;
                        for (int dz = 0; dz < sz; ++dz)
                            for (int dy = 0; dy < sy; ++dy)
                                for (int dx = 0; dx < sx; ++dx) {
                                    const int zz = cube ? k : sz * k + dz;
                                    sum += read(src + (static_cast<size_t>(zz) * h + sy * y + dy) * w + sx * x + dx, c);
                                }
                        store(dst + (static_cast<size_t>(k) * nh + y) * nw + x, c, static_cast<float>(sum * norm));
                    }
    }
}

// What a Unorm8 texture stores for v: v rounded to the nearest k / 255 (clamped to [0, 1]), as k.
uint8_t unorm8(float v) {
    const float q = std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f;
    return static_cast<uint8_t>(std::lround(q * 255.0f));
}

// unorm8(v) for v in [0, 1], without the two libm calls: v * 255 rounded half up in double
// (exact for a float). Equal to unorm8 for every float in [0, 1] (checked exhaustively), which is
// where a MIP level's box averages of k / 255 lie.
inline uint8_t unorm8_unit(float v) {
    return static_cast<uint8_t>(static_cast<int>(static_cast<double>(v * 255.0f) + 0.5));
}

// The texels of one load, either host floats or bytes read as byte / 255.
struct Texels {
    const float* floats = nullptr;
    const uint8_t* bytes = nullptr;
    float operator[](size_t i) const { return floats ? floats[i] : static_cast<float>(bytes[i]) / 255.0f; }
};

// Float32 storage: RGBA fp32 per texel, channels beyond the texture's 0.
void fill_float32(Storage& s, ir::TextureKind kind, int channels, size_t level0, size_t total, Texels in) {
    float* t = s.zeroed(4 * total, s.texels);
    for (size_t i = 0; i < level0; ++i)
        for (int c = 0; c < channels; ++c) t[4 * i + c] = in[i * channels + c];
    build_mips(
        s.data, kind, channels, [t](size_t i, int c) { return t[4 * i + c]; },
        [t](size_t i, int c, float v) { t[4 * i + c] = v; });
    s.data.texels = t;
}

// A Unorm8 level of a 1D or 2D chain from the level below: build_mips' box average (the same
// sums in the same order, in double) with each source word read once for all its channels.
void unorm8_level(const uint32_t* src, uint32_t* dst, int w, int h, int nw, int nh, int channels,
                  const std::array<float, 256>& value) {
    const int sx = w > 1 ? 2 : 1, sy = h > 1 ? 2 : 1;
    const float norm = 1.0f / static_cast<float>(sx * sy);
    for (int y = 0; y < nh; ++y)
        for (int x = 0; x < nw; ++x) {
            const uint32_t* a = src + static_cast<size_t>(sy * y) * w + sx * x;
            const uint32_t t[4] = {a[0], a[sx - 1], a[(sy - 1) * w], a[(sy - 1) * w + sx - 1]};
            uint32_t out = 0;
            for (int c = 0; c < channels; ++c) {
                const int b = 8 * c;
                double sum = 0;
                sum += value[(t[0] >> b) & 255];
                if (sx == 2) sum += value[(t[1] >> b) & 255];
                if (sy == 2) {
                    sum += value[(t[2] >> b) & 255];
                    if (sx == 2) sum += value[(t[3] >> b) & 255];
                }
                out |= static_cast<uint32_t>(unorm8_unit(static_cast<float>(sum * norm))) << b;
            }
            dst[static_cast<size_t>(y) * nw + x] = out;
        }
}

// Unorm8 storage: one word per texel, channel c in bits 8c..8c+7, built without a float copy.
// Every level is what rounding the Float32 chain's levels (each built from the rounded level
// below) would give: a level reads its source texels back as k / 255.
void fill_unorm8(Storage& s, ir::TextureKind kind, int channels, size_t level0, size_t total, Texels in) {
    static const auto value = [] {
        std::array<float, 256> v;
        for (int k = 0; k < 256; ++k) v[k] = static_cast<float>(k) / 255.0f;
        return v;
    }();
    uint32_t* w = s.zeroed(total + 1, s.packed);  // + the readable word TextureData promises
    if (in.bytes && channels == 3) {
        for (size_t i = 0; i < level0; ++i) {
            const uint8_t* b = in.bytes + 3 * i;
            w[i] = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16;
        }
    } else {
        for (size_t i = 0; i < level0; ++i)
            for (int c = 0; c < channels; ++c) {
                const size_t j = i * channels + c;
                w[i] |= static_cast<uint32_t>(in.bytes ? in.bytes[j] : unorm8(in.floats[j])) << (8 * c);
            }
    }
    const ir::TextureData& d = s.data;
    if (kind != ir::TextureKind::Cube && d.depth[0] == 1) {
        for (int l = 1; l < d.levels; ++l)
            unorm8_level(w + d.offset[l - 1], w + d.offset[l], d.width[l - 1], d.height[l - 1], d.width[l], d.height[l],
                         channels, value);
    } else {
        build_mips(
            d, kind, channels, [w](size_t i, int c) { return value[(w[i] >> (8 * c)) & 255]; },
            [w](size_t i, int c, float v) { w[i] |= static_cast<uint32_t>(unorm8_unit(v)) << (8 * c); });
    }
    s.data.texels = w;
}

void load_texels(uint32_t id, int width, int height, int depth, Texels in) {
    Registry& r = registry();
    std::unique_lock lock(r.mutex);
    auto it = r.entries.find(id);
    if (it == r.entries.end())
        throw Error("texture #" + std::to_string(id) + ": load() after the texture was destroyed");
    const Entry e = it->second;
    lock.unlock();
    const bool cube = e.kind == ir::TextureKind::Cube;
    if (width < 1 || height < 1 || depth < 1 || (cube && width != height) || width > (1 << 16) || height > (1 << 16) ||
        depth > (1 << 16) || static_cast<double>(width) * height * depth > (1 << 28))
        throw Error("texture '" + e.name + "': load(" + std::to_string(width) + " x " + std::to_string(height) + " x " +
                    std::to_string(depth) +
                    ") is not a valid size (1..65536 per axis, at most 2^28 texels, cube faces square)");
    if (in.floats == nullptr && in.bytes == nullptr) throw Error("texture '" + e.name + "': load() with no texels");
    auto s = std::make_shared<Storage>();
    // The whole chain's room at once (Storage::zeroed), touched once: page faults cost 10-17 us
    // per 4 KiB on the machines measured, and a float copy of two 256^2 textures was 24 ms of
    // the phong scene's warm first frame.
    const size_t total = plan_levels(s->data, e.kind, width, height, depth, e.sampler.mip != MipFilter::None);
    const size_t level0 = static_cast<size_t>(width) * height * depth;
    if (e.sampler.format == TexelFormat::Unorm8) fill_unorm8(*s, e.kind, e.channels, level0, total, in);
    else fill_float32(*s, e.kind, e.channels, level0, total, in);
    s->bytes = s->room;
    g_upload_bytes += s->bytes;
    std::shared_ptr<const Storage> previous = std::move(s);  // after the swap: the replaced upload
    lock.lock();
    it = r.entries.find(id);
    if (it == r.entries.end()) return;
    std::swap(it->second.current, previous);
    lock.unlock();  // `previous` is freed here unless a snapshot still holds it
}

}  // namespace

uint32_t texture_create(ir::TextureKind kind, int channels, const SmSampler& sampler, const char* name) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    const uint32_t id = r.next_id++;
    r.entries[id] = Entry{kind, channels, sampler, name ? name : "texture#" + std::to_string(id), nullptr};
    return id;
}

void texture_destroy(uint32_t id) {
    Registry& r = registry();
    std::shared_ptr<const Storage> last;  // freed after the lock, if no snapshot holds it
    std::lock_guard lock(r.mutex);
    auto it = r.entries.find(id);
    if (it == r.entries.end()) return;
    last = std::move(it->second.current);
    r.entries.erase(it);
}

void texture_load(uint32_t id, int width, int height, int depth, const float* texels) {
    load_texels(id, width, height, depth, Texels{texels, nullptr});
}

void texture_load_unorm8(uint32_t id, int width, int height, int depth, const uint8_t* texels) {
    load_texels(id, width, height, depth, Texels{nullptr, texels});
}

size_t texture_upload_bytes() { return g_upload_bytes; }

Handle sample_texture(uint32_t id, Handle coord, int width) {
    Capture& c = current_capture("a texture lookup");
    const ir::TextureBinding b = texture_binding(id);
    const bool fragment = current_state()->depth >= 1;
    Handle lod;
    if (fragment && static_cast<MipFilter>(b.mip) != MipFilter::None) {
        const Handle dx = make_node(ir::Op::DerivX, {}, {coord});
        const Handle dy = make_node(ir::Op::DerivY, {}, {coord});
        lod = make_node(ir::Op::Lod, {}, {dx, dy});
        c.nodes[lod.node].attribute = id;
    } else {
        const float zero = 0.0f;
        lod = make_constant(1, &zero);
    }
    (void)width;
    Handle h = make_node(ir::Op::Sample, ir::Type::f32(b.channels), {coord, lod});
    c.nodes[h.node].attribute = id;
    return h;
}

Handle sample_texture_at(uint32_t id, Handle coord, Handle level) {
    Capture& c = current_capture("a texture lookup");
    const ir::TextureBinding b = texture_binding(id);
    Handle h = make_node(ir::Op::Sample, ir::Type::f32(b.channels), {coord, level});
    c.nodes[h.node].attribute = id;
    return h;
}

ir::TextureBinding texture_binding(uint32_t id) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.entries.find(id);
    if (it == r.entries.end()) throw Error("a texture that was destroyed (or moved from) is used in a shader");
    const Entry& e = it->second;
    ir::TextureBinding b;
    b.texture = id;
    b.name = e.name;
    b.kind = e.kind;
    b.channels = static_cast<uint8_t>(e.channels);
    b.filter = static_cast<uint8_t>(e.sampler.filter);
    b.format = static_cast<uint8_t>(e.sampler.format);
    b.mip = static_cast<uint8_t>(e.sampler.mip);
    for (int a = 0; a < 3; ++a) b.wrap[a] = static_cast<uint8_t>(e.sampler.wrap[a]);
    return b;
}

std::vector<uint32_t> texture_find(const std::string& name) { return ids_named(registry(), name); }

SmSampler texture_sampler(uint32_t id) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.entries.find(id);
    if (it == r.entries.end()) throw Error("texture #" + std::to_string(id) + " was destroyed (or moved from)");
    return it->second.sampler;
}

std::string texture_name(uint32_t id) { return texture_binding(id).name; }

void texture_load_srgb8(uint32_t id, int channels, int width, int height, int depth, const uint8_t* texels) {
    if (texture_sampler(id).format == TexelFormat::Unorm8)
        throw Error("texture '" + texture_name(id) +
                    "': load_srgb() into 8-bit linear storage (TexelFormat::Unorm8) "
                    "would round the decoded colours to 8 bits in linear light (sRGB 1/255 is 0.0003, which becomes "
                    "0); give the texture TexelFormat::Float32, or load() the bytes as they are if they hold data");
    if (texels == nullptr) throw Error("texture '" + texture_name(id) + "': load_srgb() with no texels");
    // A size texture_load refuses is refused (naming it) before anything that size is made.
    if (width < 1 || height < 1 || depth < 1 || static_cast<double>(width) * height * depth > (1 << 28))
        texture_load(id, width, height, depth, nullptr);
    float colour[256], alpha[256];
    for (int v = 0; v < 256; ++v) {
        alpha[v] = static_cast<float>(v) / 255.0f;
        colour[v] = static_cast<float>(srgb_to_linear(v / 255.0));
    }
    const size_t n = static_cast<size_t>(width) * height * depth * channels;
    std::vector<float> f(n);
    for (size_t i = 0; i < n; ++i) f[i] = (channels == 4 && i % 4 == 3 ? alpha : colour)[texels[i]];
    texture_load(id, width, height, depth, f.data());
}

std::shared_ptr<const ir::TextureData> texture_descriptor(uint32_t id, const std::string& shader) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.entries.find(id);
    if (it == r.entries.end())
        throw Error("shader '" + shader + "' uses texture #" + std::to_string(id) +
                    ", which was destroyed; keep textures alive while shaders that use them run");
    if (!it->second.current)
        throw Error("shader '" + shader + "' uses texture '" + it->second.name +
                    "', which has no texels; call load() first");
    // Shares ownership of the whole upload: the descriptor points into its texels.
    const std::shared_ptr<const Storage>& s = it->second.current;
    return std::shared_ptr<const ir::TextureData>(s, &s->data);
}

namespace {

// Perlin's improved noise made periodic with period `P` (lattice coordinates taken mod P before
// hashing): what the noise texture stores, seamless when it repeats.
double periodic_noise(double x, double y, double z, int P) {
    const int* p = ir::perlin_permutation;
    const int X = static_cast<int>(std::floor(x)), Y = static_cast<int>(std::floor(y)),
              Z = static_cast<int>(std::floor(z));
    const double f[3] = {x - X, y - Y, z - Z};
    auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
    auto grad = [](int hash, double gx, double gy, double gz) {
        const int h = hash & 15;
        const double u = h < 8 ? gx : gy, v = h < 4 ? gy : h == 12 || h == 14 ? gx : gz;
        return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
    };
    auto m = [P](int i) { return ((i % P) + P) % P; };
    double c[8];
    for (int k = 0; k < 8; ++k) {
        const int bx = k & 1, by = (k >> 1) & 1, bz = (k >> 2) & 1;
        const int h = p[p[p[m(X + bx)] + m(Y + by)] + m(Z + bz)];
        c[k] = grad(h, f[0] - bx, f[1] - by, f[2] - bz);
    }
    const double u = fade(f[0]), v = fade(f[1]), w = fade(f[2]);
    auto lerp = [](double t, double a, double b) { return a + t * (b - a); };
    for (int k = 0; k < 4; ++k) c[k] = lerp(u, c[2 * k], c[2 * k + 1]);
    for (int k = 0; k < 2; ++k) c[k] = lerp(v, c[2 * k], c[2 * k + 1]);
    return lerp(w, c[0], c[1]);
}

}  // namespace

const SmTexture3D<1>& noise_texture() {
    // 64^3 texels over a period of 8 noise units: 8 texels per noise cell (4 MB as RGBA fp32).
    static const SmTexture3D<1>* texture = [] {
        auto* t =
            new SmTexture3D<1>("smash_noise_texture", SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::None));
        const int n = noise_texture_size;
        std::vector<float> texels(static_cast<size_t>(n) * n * n);
        const double scale = noise_texture_period / static_cast<double>(n);
        for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x)
                    texels[(static_cast<size_t>(z) * n + y) * n + x] = static_cast<float>(
                        periodic_noise((x + 0.5) * scale, (y + 0.5) * scale, (z + 0.5) * scale, noise_texture_period));
        t->load(texels.data(), n, n, n);
        return t;
    }();
    return *texture;
}

float half_to_float(uint16_t h) {
    const uint32_t sign = (h & 0x8000u) << 16, exp = (h >> 10) & 0x1f, mant = h & 0x3ffu;
    uint32_t bits;
    if (exp == 0) {
        if (mant == 0) {
            bits = sign;
        } else {  // a half denormal is a normal float
            int e = -1;
            uint32_t m = mant;
            do {
                ++e;
                m <<= 1;
            } while ((m & 0x400u) == 0);
            bits = sign | ((127 - 15 - e) << 23) | ((m & 0x3ffu) << 13);
        }
    } else if (exp == 31) {
        bits = sign | 0x7f800000u | (mant << 13);
    } else {
        bits = sign | ((exp + 127 - 15) << 23) | (mant << 13);
    }
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

}  // namespace smash::detail
