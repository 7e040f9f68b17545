// How many vertices per second does the JIT shade with the paper's Phong vertex shader, against
// the reference interpreter, a scalar GLM loop and a hand-vectorisable SoA loop; and how long does
// the shader take to compile? Single-threaded. Prints figures, never fails on them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include <smash/ir/ir.hpp>

#include "phong_baselines.hpp"
#include "shaders.hpp"

namespace {

using smash::ShaderKernel;
using smash::SmShader;
using smash::bench::PhongScene;
using smash::bench::PhongVertexIn;
using smash::bench::PhongVertexOut;
using smash::ir::Tier;

constexpr int in_words = 8;    // ui 2, nm 3, pm 3
constexpr int out_words = 15;  // hv 3, uo 2, nv 3, ec 3, pd 4
constexpr size_t sizes[] = {4096, 65536};
constexpr size_t interpreter_n = 1024;
constexpr double min_time = 0.2;
constexpr int repetitions = 3;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
// This thread's CPU time: unlike wall time, it does not grow when another process shares the core.
double thread_cpu_ms() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

const char* tier_name(Tier t) { return t == Tier::Accurate ? "accurate" : "fast"; }

void set_scene(smash::examples::PhongAttributes& a, const PhongScene& s) {
    a.modelview = s.modelview;
    a.perspective = s.perspective;
    a.light_position = s.light_position;
    a.light_color = s.light_color;
}

PhongScene make_scene() {
    PhongScene s;
    const glm::mat4 rotation = glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(1.0f, 2.0f, 3.0f)));
    s.modelview = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -3.0f)) * rotation;
    s.perspective = glm::perspective(glm::radians(45.0f), 16.0f / 9.0f, 0.1f, 100.0f);
    s.light_position = glm::vec3(2.0f);
    s.light_color = glm::vec3(10.0f);
    return s;
}

// ---- Compile time ------------------------------------------------------------------------------

struct CompileTimes {
    double first_wall_ms = 0, first_cpu_ms = 0, first_kernel_ms = 0;  // the process's first compile
    double capture_ms = 0;                                            // SmBeginShader .. SmEndShader (incl. IR passes)
    std::map<Tier, std::vector<double>> warm_kernel_ms, warm_wall_ms, warm_cpu_ms;
    std::vector<double> pair_sequential_ms, pair_parallel_ms;  // Phong VS (5.1) + FS (5.2), wall
};

// Attributes for the compile-time shaders, renamed so that each capture prints (and so hashes)
// differently: the kernel cache cannot serve them, yet each is the same Phong shader.
std::deque<smash::examples::PhongAttributes> g_compile_attributes;

SmShader capture_distinct_phong(Tier tier, double* capture_ms) {
    auto& a = g_compile_attributes.emplace_back();
    const std::string tag = "_c" + std::to_string(g_compile_attributes.size());
    a.modelview.name("modelview" + tag);
    a.perspective.name("perspective" + tag);
    a.light_color.name("light_color" + tag);
    a.light_position.name("light_position" + tag);
    const auto start = Clock::now();
    SmShader s = smash::examples::phong_vertex_shader(a);
    s.set_tier(tier);
    if (capture_ms) *capture_ms = ms_since(start);
    return s;
}

// Must run before anything else touches the JIT, so that the first compile pays for LLVM's
// one-time setup (target registration, host detection, LLJIT and target machine creation).
CompileTimes measure_compile_times() {
    CompileTimes t;
    const SmShader first = capture_distinct_phong(Tier::Accurate, &t.capture_ms);
    const auto start = Clock::now();
    const double cpu_start = thread_cpu_ms();
    const ShaderKernel k = first.compile();
    t.first_cpu_ms = thread_cpu_ms() - cpu_start;
    t.first_wall_ms = ms_since(start);
    t.first_kernel_ms = k.compile_ms();
    for (int i = 0; i < 5; ++i) {
        for (Tier tier : {Tier::Accurate, Tier::Fast}) {
            const SmShader s = capture_distinct_phong(tier, nullptr);
            const auto misses = smash::jit::cache_stats().misses;
            const auto begin = Clock::now();
            const double cpu_begin = thread_cpu_ms();
            const ShaderKernel w = s.compile();
            t.warm_cpu_ms[tier].push_back(thread_cpu_ms() - cpu_begin);
            t.warm_wall_ms[tier].push_back(ms_since(begin));
            t.warm_kernel_ms[tier].push_back(w.compile_ms());
            if (smash::jit::cache_stats().misses != misses + 1)
                std::printf("warning: a compile-time shader hit the kernel cache\n");
        }
    }
    // The Phong pair, distinct each time: one after the other, then both at once (compile_all).
    std::deque<smash::examples::PhongMaterial> materials;
    for (int i = 0; i < 10; ++i) {
        auto& m = materials.emplace_back();
        m.phong_exp.name("phong_exp_p" + std::to_string(i));
        const SmShader vs = capture_distinct_phong(Tier::Accurate, nullptr);
        const SmShader fs = smash::examples::phong_fragment_shader(m);
        const auto begin = Clock::now();
        if (i % 2 == 0) {
            const ShaderKernel a = vs.compile(), b = fs.compile();
            t.pair_sequential_ms.push_back(ms_since(begin));
        } else {
            const std::vector<ShaderKernel> both = smash::compile_all({vs, fs});
            t.pair_parallel_ms.push_back(ms_since(begin));
        }
    }
    return t;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

// ---- Data --------------------------------------------------------------------------------------

// 64-byte aligned floats, zeroed (so touched) at allocation.
class AlignedFloats {
public:
    explicit AlignedFloats(size_t count)
        : p_(static_cast<float*>(std::aligned_alloc(64, (count * sizeof(float) + 63) / 64 * 64))) {
        std::fill(p_.get(), p_.get() + count, 0.0f);
    }
    float* data() const { return p_.get(); }

private:
    struct Free {
        void operator()(float* p) const { std::free(p); }
    };
    std::unique_ptr<float[], Free> p_;
};

// Every buffer is allocated and touched once, before any timing. SoA word k starts at k * stride:
// the 16 floats (one cache line) of padding per word keep the 23 arrays' element i in distinct
// L1 sets; with a stride that is a multiple of 4 KiB they would all meet in one 12-way set.
struct Data {
    size_t n = 0, stride = 0;
    PhongScene scene;
    AlignedFloats soa_in, soa_out, base_soa_out;
    std::vector<const float*> in_ptrs;
    std::vector<float*> out_ptrs, base_out_ptrs;
    std::vector<PhongVertexIn> aos_in;  // == packets
    std::vector<PhongVertexOut> aos_out, glm_out;
    std::vector<uint32_t> interp_out;

    explicit Data(size_t count)
        : n(count), stride((count + 15) / 16 * 16 + 16), soa_in(in_words * stride), soa_out(out_words * stride),
          base_soa_out(out_words * stride) {
        scene = make_scene();
        aos_in.resize(n);
        aos_out.assign(n, PhongVertexOut{});
        glm_out.assign(n, PhongVertexOut{});
        interp_out.assign(out_words * n, 0);
        std::mt19937 rng(12345);
        std::normal_distribution<float> gauss;
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        auto unit_vector = [&] {
            glm::vec3 v;
            do v = glm::vec3(gauss(rng), gauss(rng), gauss(rng));
            while (glm::dot(v, v) < 1e-6f);
            return glm::normalize(v);
        };
        for (size_t i = 0; i < n; ++i) {
            PhongVertexIn& v = aos_in[i];
            v.uv = glm::vec2(unit(rng), unit(rng));
            v.normal = unit_vector();
            v.position = unit_vector();  // on the unit sphere
            const float words[in_words] = {v.uv.x,     v.uv.y,       v.normal.x,   v.normal.y,
                                           v.normal.z, v.position.x, v.position.y, v.position.z};
            for (int k = 0; k < in_words; ++k) soa_in.data()[k * stride + i] = words[k];
        }
        for (int k = 0; k < in_words; ++k) in_ptrs.push_back(soa_in.data() + k * stride);
        for (int k = 0; k < out_words; ++k) out_ptrs.push_back(soa_out.data() + k * stride);
        for (int k = 0; k < out_words; ++k) base_out_ptrs.push_back(base_soa_out.data() + k * stride);
    }
    const uint32_t* packets_in() const { return reinterpret_cast<const uint32_t*>(aos_in.data()); }
    uint32_t* packets_out() { return reinterpret_cast<uint32_t*>(aos_out.data()); }
};

struct JitVariant {
    Tier tier;
    int width;
    ShaderKernel kernel;
    smash::UniformSnapshot uniforms;
};

struct Setup {
    smash::examples::PhongAttributes attributes;
    SmShader shaders[2];  // by tier
    std::vector<JitVariant> variants;
    std::map<size_t, std::unique_ptr<Data>> data;  // by n
    int host_width = 0;
};

// The former run_packets, kept as the transposes' baseline: the same blocks of 256 packets, copied
// to SoA scratch and back one word at a time, two pointer vectors allocated per call.
uint64_t packets_by_words(const ShaderKernel& k, const uint32_t* in, uint32_t* out, size_t n, const float* uniforms) {
    constexpr size_t block = 256;
    const int in_words = k.input_words(), out_words = k.output_words();
    thread_local std::vector<float> scratch;
    scratch.resize(static_cast<size_t>(in_words + out_words) * block);
    std::vector<const float*> in_ptrs(in_words);
    std::vector<float*> out_ptrs(out_words);
    for (int w = 0; w < in_words; ++w) in_ptrs[w] = scratch.data() + w * block;
    for (int w = 0; w < out_words; ++w) out_ptrs[w] = scratch.data() + (in_words + w) * block;
    auto* soa_in = reinterpret_cast<uint32_t*>(scratch.data());
    auto* soa_out = reinterpret_cast<uint32_t*>(scratch.data() + static_cast<size_t>(in_words) * block);
    uint64_t hits = 0;
    for (size_t first = 0; first < n; first += block) {
        const size_t count = std::min(block, n - first);
        for (size_t l = 0; l < count; ++l) {
            const uint32_t* packet = in + (first + l) * in_words;
            for (int w = 0; w < in_words; ++w) soa_in[w * block + l] = packet[w];
        }
        hits += k.run(in_ptrs.data(), out_ptrs.data(), count, uniforms);
        for (size_t l = 0; l < count; ++l) {
            uint32_t* packet = out + (first + l) * out_words;
            for (int w = 0; w < out_words; ++w) packet[w] = soa_out[w * block + l];
        }
    }
    return hits;
}

// ---- Output check ------------------------------------------------------------------------------

// Output groups in packet order, for the check's columns.
struct Group {
    const char* name;
    int word, width;
};
constexpr Group groups[] = {{"hv", 0, 3}, {"uv", 3, 2}, {"nv", 5, 3}, {"ec", 8, 3}, {"pd", 11, 4}};

// Per vertex and group: max_c |a_c - b_c| / max_c |b_c| (normwise, so that a component near zero
// does not turn a 1-ULP difference into a large relative one). Returns the max over vertices.
struct Diff {
    double group[5] = {};
    double max() const { return *std::max_element(group, group + 5); }
};
Diff compare(const std::vector<float>& a, const std::vector<float>& b, size_t n) {
    Diff d;
    for (size_t i = 0; i < n; ++i)
        for (int g = 0; g < 5; ++g) {
            double err = 0, mag = 0;
            for (int c = 0; c < groups[g].width; ++c) {
                const size_t k = i * out_words + groups[g].word + c;
                err = std::max(err, std::fabs(double(a[k]) - double(b[k])));
                mag = std::max(mag, std::fabs(double(b[k])));
            }
            d.group[g] = std::max(d.group[g], err / std::max(mag, 1e-30));
        }
    return d;
}

std::vector<float> aos_floats(const void* p, size_t n) {
    std::vector<float> v(out_words * n);
    std::memcpy(v.data(), p, v.size() * sizeof(float));
    return v;
}
std::vector<float> soa_to_aos(const std::vector<float*>& words, size_t n) {
    std::vector<float> v(out_words * n);
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < out_words; ++k) v[i * out_words + k] = words[k][i];
    return v;
}

// Runs every implementation once on the small data set and prints how far each is from the JIT
// (accurate tier, host width) and from the double-precision interpreter.
void check_outputs(Setup& s) {
    Data& d = *s.data.at(sizes[0]);
    const size_t n = d.n;
    std::vector<std::pair<std::string, std::vector<float>>> results;
    const smash::ir::Interpreter interp(s.shaders[0].program());
    const smash::UniformSnapshot& u0 = s.variants.front().uniforms;
    for (size_t i = 0; i < n; ++i)
        interp.run_packet(d.packets_in() + i * in_words, u0.data(), d.interp_out.data() + i * out_words);
    const std::vector<float> reference = aos_floats(d.interp_out.data(), n);
    for (JitVariant& v : s.variants) {
        const std::string label = std::string("jit ") + tier_name(v.tier) + " w" + std::to_string(v.width);
        v.kernel.run(d.in_ptrs.data(), d.out_ptrs.data(), n, v.uniforms.data());
        results.emplace_back(label + " soa", soa_to_aos(d.out_ptrs, n));
        v.kernel.run_packets(d.packets_in(), d.packets_out(), n, v.uniforms.data());
        results.emplace_back(label + " packets", aos_floats(d.aos_out.data(), n));
        if (std::memcmp(d.aos_out.data(), soa_to_aos(d.out_ptrs, n).data(), n * out_words * sizeof(float)) != 0)
            std::printf("warning: %s: run_packets differs from the SoA kernel\n", label.c_str());
        packets_by_words(v.kernel, d.packets_in(), d.packets_out(), n, v.uniforms.data());
        if (std::memcmp(d.aos_out.data(), soa_to_aos(d.out_ptrs, n).data(), n * out_words * sizeof(float)) != 0)
            std::printf("warning: %s: the word copies differ from the SoA kernel\n", label.c_str());
    }
    smash::bench::phong_glm(d.scene, d.aos_in.data(), d.glm_out.data(), n);
    results.emplace_back("scalar glm", aos_floats(d.glm_out.data(), n));
    smash::bench::phong_soa(d.scene, d.in_ptrs.data(), d.base_out_ptrs.data(), n);
    results.emplace_back("hand soa", soa_to_aos(d.base_out_ptrs, n));

    const std::vector<float>& jit = results.front().second;  // accurate, host width, soa
    std::printf("\nOutput check, n = %zu: max over vertices of max_c|a-b| / max_c|b| per output\n", n);
    std::printf("%-26s %-47s %s\n", "", "vs JIT accurate (host width)", "vs interpreter (double)");
    std::printf("%-26s", "implementation");
    for (int r = 0; r < 2; ++r)
        for (const Group& g : groups) std::printf(" %8s", g.name);
    std::printf("\n");
    auto row = [&](const std::string& name, const std::vector<float>& out) {
        const Diff a = compare(out, jit, n), b = compare(out, reference, n);
        std::printf("%-26s", name.c_str());
        for (double e : a.group) std::printf(" %8.1e", e);
        for (double e : b.group) std::printf(" %8.1e", e);
        std::printf("\n");
    };
    row("interpreter", reference);
    for (const auto& [name, out] : results) row(name, out);
    std::printf("(ec = light_color * rsq * max(0, nv.lvv): near grazing vertices the dot product cancels, so ec's\n"
                " relative error there is that of a small difference; the other outputs are within a few ULP.)\n\n");
}

// ---- Benchmarks --------------------------------------------------------------------------------

void bm_jit_soa(benchmark::State& state, const JitVariant* v, Data* d) {
    for (auto _ : state) {
        v->kernel.run(d->in_ptrs.data(), d->out_ptrs.data(), d->n, v->uniforms.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d->n));
}

void bm_jit_packets_by_words(benchmark::State& state, const JitVariant* v, Data* d) {
    for (auto _ : state) {
        packets_by_words(v->kernel, d->packets_in(), d->packets_out(), d->n, v->uniforms.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d->n));
}

void bm_jit_packets(benchmark::State& state, const JitVariant* v, Data* d) {
    for (auto _ : state) {
        v->kernel.run_packets(d->packets_in(), d->packets_out(), d->n, v->uniforms.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d->n));
}

void bm_interpreter(benchmark::State& state, const smash::ir::Interpreter* interp, const float* uniforms, Data* d) {
    const size_t n = std::min(interpreter_n, d->n);
    for (auto _ : state) {
        for (size_t i = 0; i < n; ++i)
            interp->run_packet(d->packets_in() + i * in_words, uniforms, d->interp_out.data() + i * out_words);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

void bm_scalar_glm(benchmark::State& state, Data* d) {
    for (auto _ : state) {
        smash::bench::phong_glm(d->scene, d->aos_in.data(), d->glm_out.data(), d->n);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d->n));
}

void bm_hand_soa(benchmark::State& state, Data* d) {
    for (auto _ : state) {
        smash::bench::phong_soa(d->scene, d->in_ptrs.data(), d->base_out_ptrs.data(), d->n);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d->n));
}

std::string jit_name(const char* layout, const JitVariant& v, size_t n) {
    return std::string("jit_") + layout + "/" + tier_name(v.tier) + "/w" + std::to_string(v.width) + "/" +
           std::to_string(n);
}

void register_all(Setup& s, const smash::ir::Interpreter* interp) {
    auto tune = [](benchmark::internal::Benchmark* b) {
        b->MinTime(min_time)->Repetitions(repetitions)->Unit(benchmark::kMicrosecond);
    };
    for (size_t n : sizes) {
        Data* d = s.data.at(n).get();
        for (const JitVariant& v : s.variants)
            tune(benchmark::RegisterBenchmark(jit_name("soa", v, n).c_str(), bm_jit_soa, &v, d));
        for (const JitVariant& v : s.variants) {
            tune(benchmark::RegisterBenchmark(jit_name("packets", v, n).c_str(), bm_jit_packets, &v, d));
            tune(benchmark::RegisterBenchmark(jit_name("packets_by_words", v, n).c_str(), bm_jit_packets_by_words, &v,
                                              d));
        }
        tune(benchmark::RegisterBenchmark(("scalar_glm/" + std::to_string(n)).c_str(), bm_scalar_glm, d));
        tune(benchmark::RegisterBenchmark(("hand_soa/" + std::to_string(n)).c_str(), bm_hand_soa, d));
    }
    tune(benchmark::RegisterBenchmark(("interpreter/" + std::to_string(interpreter_n)).c_str(), bm_interpreter, interp,
                                      s.variants.front().uniforms.data(), s.data.at(sizes[0]).get()));
}

// Shows only each benchmark's median over its repetitions (or its one run), and keeps its
// items/s for the summary.
class MedianReporter : public benchmark::ConsoleReporter {
public:
    // Colour only on a terminal, as the library's own console reporter does by default.
    MedianReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_Color : OO_None) {}

    std::map<std::string, double> items_per_second;  // by registered name

    void ReportRuns(const std::vector<Run>& runs) override {
        std::vector<Run> shown;
        for (const Run& r : runs) {
            const bool keep =
                r.error_occurred || (r.repetitions > 1 ? r.run_type == Run::RT_Aggregate && r.aggregate_name == "median"
                                                       : r.run_type == Run::RT_Iteration);
            if (!keep) continue;
            if (auto it = r.counters.find("items_per_second"); it != r.counters.end() && !r.error_occurred)
                items_per_second[r.run_name.function_name] = it->second.value;
            shown.push_back(r);
        }
        if (!shown.empty()) ConsoleReporter::ReportRuns(shown);
    }
};

// ---- Summary -----------------------------------------------------------------------------------

void print_summary(const Setup& s, const CompileTimes& t, const std::map<std::string, double>& ips) {
    auto rate = [&](const std::string& name) {
        auto it = ips.find(name);
        return it == ips.end() ? 0.0 : it->second;
    };
    auto find = [&](Tier tier, int width) -> const JitVariant* {
        for (const JitVariant& v : s.variants)
            if (v.tier == tier && v.width == width) return &v;
        return nullptr;
    };
    const double interp = rate("interpreter/" + std::to_string(interpreter_n));
    std::printf("\n==== Summary: Phong vertex shader, one thread, CPU %s, host width %d ====\n",
                smash::jit::host_cpu().c_str(), s.host_width);
    std::printf("Median of %d repetitions, min time %.1f s each; Mvert/s (ns/vertex). The interpreter ran n = %zu.\n\n",
                repetitions, min_time, interpreter_n);
    std::printf("%-34s", "implementation");
    for (size_t n : sizes) std::printf(" %22s", ("n = " + std::to_string(n)).c_str());
    std::printf("\n");
    auto line = [&](const std::string& label, const std::string& prefix) {
        std::printf("%-34s", label.c_str());
        for (size_t n : sizes) {
            const double r = rate(prefix + std::to_string(n));
            if (r > 0) std::printf("  %9.1f (%7.2f ns)", r * 1e-6, 1e9 / r);
            else std::printf(" %22s", "-");
        }
        std::printf("\n");
    };
    for (const JitVariant& v : s.variants) {
        const std::string tail = std::string(tier_name(v.tier)) + "/w" + std::to_string(v.width) + "/";
        line("jit soa " + tail, "jit_soa/" + tail);
        line("jit packets " + tail, "jit_packets/" + tail);
        line("jit packets, word copies " + tail, "jit_packets_by_words/" + tail);
    }
    line("scalar glm (AoS)", "scalar_glm/");
    line("hand-written soa", "hand_soa/");
    std::printf("%-34s  %9.3f (%7.0f ns)\n", "interpreter (double, per packet)", interp * 1e-6,
                interp > 0 ? 1e9 / interp : 0);

    std::printf("\nRatios at the host width (w%d), JIT throughput / baseline throughput:\n", s.host_width);
    std::printf("%-26s %8s %14s %14s %14s\n", "", "n", "/ interpreter", "/ scalar glm", "/ hand soa");
    std::printf("%-26s %8s %14s %14s %14s\n", "target", "", ">= 50x", ">= 4x", ">= 0.8x");
    for (const char* layout : {"soa", "packets"})
        for (Tier tier : {Tier::Accurate, Tier::Fast}) {
            const JitVariant* v = find(tier, s.host_width);
            if (!v) continue;
            for (size_t n : sizes) {
                const std::string tail =
                    std::string(tier_name(tier)) + "/w" + std::to_string(v->width) + "/" + std::to_string(n);
                const double jit = rate(std::string("jit_") + layout + "/" + tail);
                if (jit <= 0) continue;  // filtered out
                const double glm = rate("scalar_glm/" + std::to_string(n)), soa = rate("hand_soa/" + std::to_string(n));
                auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
                auto mark = [](double r, double target) { return r >= target ? ' ' : '!'; };
                const double ri = ratio(jit, interp), rg = ratio(jit, glm), rs = ratio(jit, soa);
                std::printf("%-26s %8zu %12.1fx%c %12.2fx%c %12.2fx%c\n",
                            ("jit " + std::string(layout) + " " + tier_name(tier)).c_str(), n, ri, mark(ri, 50), rg,
                            mark(rg, 4), rs, mark(rs, 0.8));
            }
        }
    std::printf("('!' marks a ratio below its target.)\n");

    std::printf("\nAoS packets / the SoA kernel of the same tier and width (target >= 0.5x):\n");
    std::printf("%-26s %8s %14s %14s\n", "", "n", "run_packets", "word copies");
    for (const JitVariant& v : s.variants)
        for (size_t n : sizes) {
            const std::string tail =
                std::string(tier_name(v.tier)) + "/w" + std::to_string(v.width) + "/" + std::to_string(n);
            const double soa = rate("jit_soa/" + tail);
            if (soa <= 0) continue;
            const double packets = rate("jit_packets/" + tail) / soa,
                         words = rate("jit_packets_by_words/" + tail) / soa;
            std::printf("%-26s %8zu %12.2fx%c %12.2fx\n",
                        ("jit " + std::string(tier_name(v.tier)) + " w" + std::to_string(v.width)).c_str(), n, packets,
                        packets >= 0.5 ? ' ' : '!', words);
        }

    std::printf("\nCompile time of the Phong shaders at the host width (target < 30 ms for the VS+FS pair):\n");
    std::printf("  capture + IR passes (SmBeginShader..SmEndShader)          %8.2f ms\n", t.capture_ms);
    std::printf("  first-ever compile (incl. LLVM/LLJIT one-time setup): wall %6.2f ms, thread CPU %6.2f ms\n",
                t.first_wall_ms, t.first_cpu_ms);
    std::printf("  first-ever compile, kernel.compile_ms (lower+opt+codegen, wall) %6.2f ms\n", t.first_kernel_ms);
    for (Tier tier : {Tier::Accurate, Tier::Fast}) {
        const auto& k = t.warm_kernel_ms.at(tier);
        const auto& c = t.warm_cpu_ms.at(tier);
        std::printf("  warm compile, distinct shader, %-8s: compile_ms median %6.2f (min %6.2f), thread CPU median "
                    "%6.2f ms (%zu shaders)\n",
                    tier_name(tier), median(k), *std::min_element(k.begin(), k.end()), median(c), k.size());
    }
    std::printf("  the benchmark's own kernels (cold, distinct keys), compile_ms:");
    for (const JitVariant& v : s.variants)
        std::printf(" %s/w%d %.1f", tier_name(v.tier), v.width, v.kernel.compile_ms());
    std::printf("\n");
    std::printf("  Phong pair (5.1 + 5.2), warm, wall: one after the other median %6.2f ms, compile_all (2 threads) "
                "median %6.2f ms (target < 30 ms)\n",
                median(t.pair_sequential_ms), median(t.pair_parallel_ms));
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    // Compiles measured from scratch, never from the disk cache (bench/startup measures that).
    smash::jit::set_cache_options({false, "", 0});
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

    const CompileTimes times = measure_compile_times();

    Setup s;
    s.host_width = smash::jit::host_width();
    const PhongScene scene = make_scene();
    set_scene(s.attributes, scene);
    for (Tier tier : {Tier::Accurate, Tier::Fast}) {
        s.shaders[int(tier)] = smash::examples::phong_vertex_shader(s.attributes);
        s.shaders[int(tier)].set_tier(tier);
    }
    for (Tier tier : {Tier::Accurate, Tier::Fast})
        for (int width : {16, 8, 4}) {
            if (!smash::jit::width_supported(width)) continue;
            ShaderKernel k = s.shaders[int(tier)].compile(smash::jit::Options{width});
            smash::UniformSnapshot u = k.uniforms();
            s.variants.push_back({tier, width, std::move(k), std::move(u)});
        }
    // Host width first: the check's reference and the summary's ratios use it.
    std::stable_partition(s.variants.begin(), s.variants.end(),
                          [&](const JitVariant& v) { return v.width == s.host_width; });
    std::stable_partition(s.variants.begin(), s.variants.end(),
                          [](const JitVariant& v) { return v.tier == Tier::Accurate; });
    for (size_t n : sizes) s.data[n] = std::make_unique<Data>(n);

    std::printf("CPU %s, host SIMD width %d; Phong VS: %d input words, %d output words, %d uniform words\n",
                smash::jit::host_cpu().c_str(), s.host_width, s.variants.front().kernel.input_words(),
                s.variants.front().kernel.output_words(), s.variants.front().kernel.uniform_words());
    check_outputs(s);

    const smash::ir::Interpreter interp(s.shaders[0].program());
    register_all(s, &interp);
    MedianReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    print_summary(s, times, reporter.items_per_second);
    benchmark::Shutdown();
    return 0;
}
