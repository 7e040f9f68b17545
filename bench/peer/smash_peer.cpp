#include "smash_peer.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <vector>

#include <smash/jit/kernel.hpp>

#include <sys/resource.h>

#include <smash/pipeline/pipeline.hpp>
#include <smash/smash.hpp>

namespace smash::peer {

namespace {

using clock_type = std::chrono::steady_clock;

long minor_faults() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}
// The process's CPU time in ms (every thread).
double cpu_ms() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

double ms_since(clock_type::time_point t0) {
    return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

// RGB bytes of an RGBA8 level (the textures have 3 channels).
std::vector<uint8_t> rgb_bytes(const TextureLevel& l) {
    std::vector<uint8_t> out(size_t(l.width) * l.height * 3);
    for (size_t i = 0, n = size_t(l.width) * l.height; i < n; ++i)
        for (int c = 0; c < 3; ++c) out[3 * i + c] = l.rgba8[4 * i + c];
    return out;
}

SmSampler mip_sampler() {
    return SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8);
}
SmSampler table_sampler() {
    return SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::None, TexelFormat::Unorm8);
}

}  // namespace

struct SmashRenderer::Impl {
    SmAttributeAffXform3x4f modelview{"peer_modelview"};
    SmAttributeProjXform4x4f perspective{"peer_perspective"};
    SmAttributeColor3f light_color{"peer_light_color"};
    SmAttributePoint3f light_position{"peer_light_position"};
    SmAttributeAffXform3x4f marble_a{"peer_marble_a"};  // A in the upper 3x3, no translation
    SmTexture2D<3> kd_tex{"peer_kd_tex", mip_sampler()};
    SmTexture2D<3> ks_tex{"peer_ks_tex", mip_sampler()};
    SmTexture1D<3> kd_tab{"peer_kd_tab", table_sampler()};
    SmTexture1D<3> ks_tab{"peer_ks_tab", table_sampler()};
    int captures = 0;

    // docs/peer-scene.md's vertex shader. Outputs (= fragment inputs, in order): nv, hv, ec, uv, xm.
    SmShader vertex_shader(const std::string& name) {
        // clang-format off
        SmShader vs = SmBeginShader(0, name.c_str()); {
            SmInputTexCoord2f ui;  // uv_in
            SmInputNormal3f nm;    // normal (MCS)
            SmInputPoint3f pm;     // position (MCS)

            SmOutputNormal3f nv;
            SmOutputVector3f hv;
            SmOutputColor3f ec;
            SmOutputTexCoord2f uo;
            SmOutputPoint3f xm;
            SmOutputPoint4f pd;

            SmRegPoint3f pv = modelview * pm;
            pd = perspective * pv;
            // normal_matrix = inverse transpose of the modelview's 3x3: n * inverse(modelview).
            nv = normalize(nm * inverse(modelview));
            SmRegVector3f lvv = light_position - pv;
            SmRegParam1f rsq = 1.0 / (lvv | lvv);
            lvv *= sqrt(rsq);
            ec = light_color * rsq * max(0, (nv | lvv));
            SmRegVector3f vv = -normalize(pv);
            hv = normalize(lvv + vv);
            uo = ui;
            xm = pm;
        } SmEndShader();
        // clang-format on
        return vs;
    }

    SmShader phong_shader(const std::string& name) {
        // clang-format off
        SmShader fs = SmBeginShader(1, name.c_str()); {
            SmInputNormal3f nv;
            SmInputVector3f hv;
            SmInputColor3f ec;
            SmInputTexCoord2f u;
            SmInputPoint3f xm;  // unread: not interpolated, not computed
            SmInputParam1f pdz;
            SmInputParam2us pdxy;

            SmOutputColor3f fc;  // the pipeline writes alpha = 1 for a 3-component colour
            SmOutputParam1f fpdz;
            SmOutputParam2us fpdxy;

            SmRegColor3f kd = kd_tex[u];
            SmRegColor3f ks = ks_tex[u];
            SmRegParam1f c = max((normalize(hv) | normalize(nv)), 0);
            fc = (kd + ks * pow(c, 40)) * ec;
            fpdz = pdz;
            fpdxy = pdxy;
        } SmEndShader();
        // clang-format on
        return fs;
    }

    SmShader marble_shader(const std::string& name, double scale, int octaves) {
        std::vector<double> alpha;
        for (int i = 0; i < octaves; ++i) alpha.push_back(std::ldexp(1.0, -i));  // 0.5^i
        // clang-format off
        SmShader fs = SmBeginShader(1, name.c_str()); {
            SmInputNormal3f nv;
            SmInputVector3f hv;
            SmInputColor3f ec;
            SmInputTexCoord2f uv;  // unread
            SmInputPoint3f xm;
            SmInputParam1f pdz;
            SmInputParam2us pdxy;

            SmOutputColor3f fc;
            SmOutputParam1f fpdz;
            SmOutputParam2us fpdxy;

            SmRegPoint3f x = xm * scale;
            SmRegTexCoord1f u = (x | (marble_a * x)) + turbulence(alpha, x);
            SmRegColor3f kd = kd_tab[u];
            SmRegColor3f ks = ks_tab[u];
            SmRegParam1f c = max((normalize(hv) | normalize(nv)), 0);
            fc = (kd + ks * pow(c, 40)) * ec;
            fpdz = pdz;
            fpdxy = pdxy;
        } SmEndShader();
        // clang-format on
        return fs;
    }
};

SmashRenderer::SmashRenderer(const PeerScene& scene) : scene_(scene), impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.modelview = scene.modelview;
    m.perspective = scene.perspective;
    m.light_color = scene.light_color;
    m.light_position = scene.light_position;
    glm::mat4 a(0.0f);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) a[c][r] = float(scene.marble_a[c][r]);
    a[3][3] = 1;
    m.marble_a = a;
    const std::vector<uint8_t> kd = rgb_bytes(scene.kd_tex[0]), ks = rgb_bytes(scene.ks_tex[0]);
    m.kd_tex.load(kd.data(), scene.kd_tex[0].width, scene.kd_tex[0].height);
    m.ks_tex.load(ks.data(), scene.ks_tex[0].width, scene.ks_tex[0].height);
    const std::vector<uint8_t> kt = rgb_bytes(scene.kd_tab), kst = rgb_bytes(scene.ks_tab);
    m.kd_tab.load(kt.data(), scene.kd_tab.width);
    m.ks_tab.load(kst.data(), scene.ks_tab.width);
}

SmashRenderer::~SmashRenderer() = default;

std::string SmashRenderer::check_mip_chains() const {
    const struct {
        const char* name;
        uint32_t id;
        const MipChain* chain;
    } textures[] = {{"kd_tex", impl_->kd_tex.id(), &scene_.kd_tex}, {"ks_tex", impl_->ks_tex.id(), &scene_.ks_tex}};
    char buf[256];
    for (const auto& t : textures) {
        const std::shared_ptr<const ir::TextureData> d = detail::texture_descriptor(t.id, "peer mip check");
        if (d->levels != int(t.chain->size())) {
            std::snprintf(buf, sizeof buf, "%s: smash has %d levels, the scene %zu", t.name, d->levels,
                          t.chain->size());
            return buf;
        }
        const uint32_t* texels = static_cast<const uint32_t*>(d->texels);
        for (int k = 0; k < d->levels; ++k) {
            const TextureLevel& l = (*t.chain)[k];
            if (d->width[k] != l.width || d->height[k] != l.height) {
                std::snprintf(buf, sizeof buf, "%s level %d: smash %dx%d, scene %dx%d", t.name, k, d->width[k],
                              d->height[k], l.width, l.height);
                return buf;
            }
            for (int i = 0; i < l.width * l.height; ++i) {
                const uint32_t w = texels[d->offset[k] + i];
                for (int c = 0; c < 3; ++c) {
                    const int s = int((w >> (8 * c)) & 255), g = l.rgba8[4 * size_t(i) + c];
                    if (s != g) {
                        std::snprintf(buf, sizeof buf, "%s level %d texel (%d, %d) channel %d: smash %d, scene %d",
                                      t.name, k, i % l.width, i / l.width, c, s, g);
                        return buf;
                    }
                }
            }
        }
    }
    return {};
}

std::pair<SmShader, SmShader> SmashRenderer::capture(Shading which) {
    Impl& m = *impl_;
    const std::string suffix = "_" + std::to_string(m.captures++);
    SmShader vs = m.vertex_shader("peer_vs" + suffix);
    SmShader fs = which == Shading::phong
                      ? m.phong_shader("peer_phong" + suffix)
                      : m.marble_shader("peer_marble" + suffix, scene_.marble_scale, scene_.turbulence_octaves);
    return {vs, fs};
}

SmashTiming SmashRenderer::render(Shading which, int threads, bool fast, Image& out, int frames, int warmup) {
    const auto t0 = clock_type::now();
    std::pair<SmShader, SmShader> shaders = capture(which);
    const double capture_ms = ms_since(t0);
    SmashTiming t = render(std::move(shaders), threads, fast, out, frames, warmup);
    t.capture_ms = capture_ms;
    t.first_frame_ms += capture_ms;
    return t;
}

SmashTiming SmashRenderer::render(std::pair<SmShader, SmShader> shaders, int threads, bool fast, Image& out, int frames,
                                  int warmup) {
    SmashTiming t;
    const auto t0 = clock_type::now();
    auto& [vs, fs] = shaders;
    if (fast) {
        vs.set_tier(ir::Tier::Fast);
        fs.set_tier(ir::Tier::Fast);
    }
    pipeline::ContextOptions o;
    o.width = scene_.width;
    o.height = scene_.height;
    o.threads = threads;
    o.samples = samples_;
    o.front_first = front_first_;
    pipeline::Context ctx(o);
    ctx.bind(vs);
    ctx.bind(fs);
    ctx.depth_test(true);
    ctx.depth_write(true);
    ctx.depth_func(pipeline::DepthFunc::Less);
    ctx.cull(pipeline::CullMode::None);
    ctx.clear_color(0, 0, 0, 0);
    ctx.clear_depth(1);
    const size_t stride = PeerScene::floats_per_vertex * sizeof(float);
    const float* v = scene_.vertices.data();
    const size_t n = scene_.vertices.size() / PeerScene::floats_per_vertex;  // vertices: draws are checked against it
    ctx.param_pointer(0, 2, stride, v + 6, n);                               // ui
    ctx.param_pointer(1, 3, stride, v + 3, n);                               // nm
    ctx.param_pointer(2, 3, stride, v, n);                                   // pm
    const int count = int(scene_.indices.size());
    auto frame = [&] {
        ctx.clear(true, true);
        ctx.draw_elements(pipeline::Primitive::Triangles, count, scene_.indices.data());
        ctx.finish();
    };
    t.context_ms = ms_since(t0);
    const long faults0 = minor_faults();
    const auto d0 = clock_type::now();
    frame();
    t.first_pixel = clock_type::now();
    t.first_draw_ms = ms_since(d0);
    t.first_draw_faults = minor_faults() - faults0;
    t.first_frame_ms = ms_since(t0);
    // The timed frames are the steady state: the first tier's kernels (interpreted or Quick, where
    // no cache had the Full ones) give way to the background's Full kernels at the next draw. On
    // a machine whose cores all draw, that idle-priority compile would otherwise wait for a pause.
    jit::wait_for_background_compiles();
    for (int i = 0; i < warmup; ++i) frame();
    std::vector<double> ms, cpu;
    ctx.reset_timings();
    for (int i = 0; i < frames; ++i) {
        ctx.reset_stats();
        const long f = minor_faults();
        const double c0 = cpu_ms();
        const auto f0 = clock_type::now();
        frame();
        ms.push_back(ms_since(f0));
        cpu.push_back(cpu_ms() - c0);
        if (i == 0) t.second_frame_faults = minor_faults() - f;
    }
    for (double m : ms) t.total_ms += m;
    std::sort(ms.begin(), ms.end());
    std::sort(cpu.begin(), cpu.end());
    t.median_cpu_ms = cpu.size() % 2 ? cpu[cpu.size() / 2] : 0.5 * (cpu[cpu.size() / 2 - 1] + cpu[cpu.size() / 2]);
    t.frames = frames;
    t.min_ms = ms.front();
    t.median_ms = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
    const pipeline::Stats& s = ctx.stats();
    t.fragments_covered = int64_t(s.fragments_covered);
    t.fragments_early_z_rejected = int64_t(s.fragments_early_z_rejected);
    t.fragments_overdrawn = int64_t(s.fragments_overdrawn);
    t.fragments_shaded = int64_t(s.fragments_shaded);
    t.lanes_shaded = int64_t(s.lanes_shaded);
    t.fragments_written = int64_t(s.fragments_written);
    t.fragments_depth_failed = int64_t(s.fragments_depth_failed);
    t.triangles_in = int64_t(s.triangles_in);
    t.stats = pipeline::to_string(s);
    t.phases = ctx.timings();
    out.resize(scene_.width, scene_.height);
    ctx.read_color(out.rgba.data());
    return t;
}

Image read_pfm(const std::string& path) {
    std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) throw std::runtime_error("read_pfm: cannot open " + path);
    char magic[3] = {};
    int w = 0, h = 0;
    double scale = 0;
    if (std::fscanf(f.get(), "%2s %d %d %lf", magic, &w, &h, &scale) != 4 || w <= 0 || h <= 0)
        throw std::runtime_error("read_pfm: bad header in " + path);
    const int channels = std::strcmp(magic, "PF") == 0 ? 3 : std::strcmp(magic, "Pf") == 0 ? 1 : 0;
    if (!channels) throw std::runtime_error("read_pfm: not a PFM file: " + path);
    std::fgetc(f.get());  // the single whitespace after the scale
    std::vector<float> data(size_t(w) * h * channels);
    if (std::fread(data.data(), sizeof(float), data.size(), f.get()) != data.size())
        throw std::runtime_error("read_pfm: short file " + path);
    const bool big_endian_file = scale > 0;
    if (big_endian_file != (std::endian::native == std::endian::big))
        for (float& x : data) x = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<uint32_t>(x)));
    Image img;
    img.resize(w, h);
    for (size_t i = 0, n = size_t(w) * h; i < n; ++i) {
        for (int c = 0; c < 3; ++c) img.rgba[4 * i + c] = data[i * channels + (channels == 3 ? c : 0)];
        img.rgba[4 * i + 3] = 1;
    }
    return img;
}

}  // namespace smash::peer
