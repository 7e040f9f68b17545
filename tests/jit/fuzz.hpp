// The randomized differential fuzzer: a random program (fuzz_generate.hpp) goes through
// ir::verify, ir::optimize and jit::compile at the planned widths and tiers; every kernel lane and
// the optimised program's interpreter run are judged against the unoptimised interpreter within
// the bounds of fuzz_bounds.hpp. Header-only and without gtest: tests/jit/fuzz_test.cpp and
// bench/fuzz.cpp share it.
//
// Each kernel runs twice on 61 lanes (no multiple of any width; the last quad has one real lane):
// once with a lane mask that leaves whole quads, parts of quads and single lanes inactive
// (inactive lanes and lanes past n must keep their old output words; a partly active quad's
// inactive lanes are helpers whose values feed its derivatives), once with no mask. Also checked:
// the number of lanes forced out at Program::loop_limit, exactly, where no active lane is tainted.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "fuzz_generate.hpp"
#include "fuzz_shadow.hpp"
#include "smash/ir/interpreter.hpp"
#include "smash/ir/passes.hpp"
#include "smash/ir/printer.hpp"
#include "smash/ir/verify.hpp"
#include "smash/jit/kernel.hpp"

namespace smash::fuzz {

// Program `index` of a run seeded with `seed` (splitmix64): reproducible one by one.
inline uint64_t program_seed(uint64_t seed, uint64_t index) {
    uint64_t z = seed + 0x9e3779b97f4a7c15ull * (index + 1);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// What to compile: the accurate tier at each of `widths`, the fast tier at each of `fast_widths`,
// and (optionally) the unoptimised program at the first width, which exercises lowering of code
// the passes would have simplified.
struct Plan {
    std::vector<int> widths;
    std::vector<int> fast_widths;
    bool unoptimized_kernel = false;
    bool analytic_derivatives = false;  // rewrite ddx/ddy by ir::analytic_derivatives first, as the pipeline does
};

struct Stats {
    size_t programs = 0, kernels = 0, instructions = 0;
    size_t lanes = 0, lanes_tainted = 0;            // per program and tier, shadow runs
    size_t components = 0, components_unknown = 0;  // of untainted lanes
    size_t limit_hits = 0;                          // lanes forced out of a loop (interpreter)
    size_t analytic = 0;                            // programs whose ddx/ddy were rewritten
    double compile_ms = 0;
    void add(const Stats& o) {
        programs += o.programs, kernels += o.kernels, instructions += o.instructions, lanes += o.lanes;
        lanes_tainted += o.lanes_tainted, components += o.components, components_unknown += o.components_unknown;
        limit_hits += o.limit_hits, compile_ms += o.compile_ms, analytic += o.analytic;
    }
};

struct Result {
    bool ok = true;
    std::string failure;  // what disagreed, the programs' dumps and the seed to reproduce it
    Stats stats;
};

inline constexpr int fuzz_lanes = 61;
inline constexpr uint32_t sentinel = 0x7fa5a5a5u;  // a NaN the kernel never writes

namespace detail {

inline std::string format(const char* fmt, double a) {
    char s[64];
    std::snprintf(s, sizeof s, fmt, a);
    return s;
}

inline std::string describe(double v) { return format("%.9g", v) + " (" + format("%a", v) + ")"; }

inline std::string describe(const Approx& a) {
    switch (a.state) {
    case Approx::Num: return describe(a.r) + " +- " + format("%.3g", a.e) + (a.exact ? " exact" : "");
    case Approx::Special: return describe(a.r) + " (special)";
    default: return describe(a.r) + " (unknown)";
    }
}

// Packed output rule: round to nearest even, clamp to 0..65535, NaN -> 0.
inline double pack_u16(double x) {
    if (!(x > 0)) return 0;
    if (x >= 65535) return 65535;
    return std::nearbyint(x);
}

// Whether `got` (a kernel float widened, the optimised interpreter's double, or a packed u16) is
// within what `a` allows.
inline bool allowed(double got, const Approx& a, bool packed) {
    if (a.unknown()) return true;
    if (packed) {
        if (a.state == Approx::Special) return got == pack_u16(a.r);
        return got >= pack_u16(a.lo()) && got <= pack_u16(a.hi());
    }
    if (a.state == Approx::Special) return std::isnan(a.r) ? std::isnan(got) : got == a.r;
    return std::isfinite(got) && std::fabs(got - a.r) <= a.e;
}

struct LaneData {
    std::vector<std::vector<uint32_t>> words;  // [input word][lane]
    std::vector<uint32_t> lane(size_t i) const {
        std::vector<uint32_t> w(words.size());
        for (size_t k = 0; k < words.size(); ++k) w[k] = words[k][i];
        return w;
    }
};

inline float input_value(std::mt19937_64& rng) {
    auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    auto i = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    const double k = u(0, 1);
    if (k < 0.50) return static_cast<float>(u(-4, 4));
    if (k < 0.65) return i(0, 9) == 0 ? -0.0f : static_cast<float>(i(-3, 3));
    if (k < 0.78) return static_cast<float>((i(0, 1) ? 1 : -1) * std::ldexp(u(1, 2), i(-20, 20)));
    if (k < 0.86) return static_cast<float>(u(-100, 100));
    if (k < 0.91) return static_cast<float>(i(-8, 8)) * 0.5f;
    if (k < 0.97) {
        const float pool[] = {0.0f, 1.0f, -1.0f, 0.5f, 2.0f, -2.0f, 3.0f, 0.25f, 10.0f, 4.0f, -0.5f};
        return pool[i(0, 10)];
    }
    const float specials[] = {INFINITY, -INFINITY, NAN, 1e-40f, -1e-40f, 3e38f, -3e38f};
    return specials[i(0, 6)];
}

inline LaneData make_lanes(const ir::Program& p, std::mt19937_64& rng) {
    LaneData d;
    d.words.assign(p.input_words(), std::vector<uint32_t>(fuzz_lanes));
    auto i = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    auto u16 = [&]() -> uint32_t {
        const int k = i(0, 9);
        return k < 7 ? i(0, 1000) : k < 9 ? i(0, 65535) : (i(0, 1) ? 65535 : 0);
    };
    for (const ir::Slot& s : p.inputs)
        for (int l = 0; l < fuzz_lanes; ++l) {
            if (s.packed) d.words[s.word][l] = u16() | u16() << 16;
            else
                for (int c = 0; c < s.width; ++c) d.words[s.word + c][l] = std::bit_cast<uint32_t>(input_value(rng));
        }
    return d;
}

// Whole quads active, inactive, or mixed (helper lanes), one bit per lane.
inline std::vector<uint32_t> make_mask(std::mt19937_64& rng) {
    std::vector<uint32_t> mask((fuzz_lanes + 31) / 32, 0);
    auto i = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    for (int q = 0; q * 4 < fuzz_lanes; ++q) {
        const int kind = i(0, 19);
        for (int l = 4 * q; l < 4 * q + 4 && l < fuzz_lanes; ++l) {
            const bool on = kind < 10 ? true : kind < 17 ? i(0, 1) == 1 : false;
            if (on) mask[l / 32] |= 1u << (l % 32);
        }
    }
    return mask;
}

// Per lane: the bound of each output component, whether the lane is judged, its limit hits.
struct Shadow {
    std::vector<std::vector<Approx>> out;  // [lane][component]
    std::vector<bool> tainted;
    std::vector<int> hits;
};

inline Shadow shadow_run(const ir::Program& p, const LaneData& d, const float* uniforms) {
    BoundEvaluator ev(p);
    Shadow s;
    s.out.resize(fuzz_lanes);
    s.tainted.resize(fuzz_lanes);
    s.hits.resize(fuzz_lanes);
    std::vector<uint32_t> zeros(std::max<size_t>(d.words.size(), 1), 0);
    std::vector<std::vector<uint32_t>> lane_words(4);
    for (int q = 0; q * 4 < fuzz_lanes; ++q) {
        BoundEvaluator::Lane lanes[4];
        for (int l = 0; l < 4; ++l) {
            const int i = 4 * q + l;
            lanes[l].phantom = i >= fuzz_lanes;
            lane_words[l] = lanes[l].phantom ? zeros : d.lane(i);
            if (lane_words[l].empty()) lane_words[l] = zeros;
            lanes[l].in = lane_words[l].data();
        }
        ev.run_quad(lanes, uniforms);
        for (int l = 0; l < 4 && 4 * q + l < fuzz_lanes; ++l) {
            s.out[4 * q + l] = lanes[l].out;
            s.tainted[4 * q + l] = lanes[l].tainted;
            s.hits[4 * q + l] = lanes[l].limit_hits;
        }
    }
    return s;
}

// The interpreter's outputs per lane, run in quads like fragments; hits summed per quad.
struct Reference {
    std::vector<std::vector<double>> out;  // [lane][component]
    std::vector<int> quad_hits;
};

inline Reference interpret(const ir::Program& p, const LaneData& d, const float* uniforms) {
    const ir::Interpreter interp(p);
    Reference r;
    const int comps = interp.output_components();
    r.out.assign(fuzz_lanes, std::vector<double>(comps));
    std::vector<std::vector<uint32_t>> lane_words(4);
    std::vector<std::vector<double>> phantom_out(4, std::vector<double>(comps));
    for (int q = 0; q * 4 < fuzz_lanes; ++q) {
        const uint32_t* in[4];
        double* out[4];
        for (int l = 0; l < 4; ++l) {
            const int i = 4 * q + l;
            lane_words[l] = i < fuzz_lanes ? d.lane(i) : std::vector<uint32_t>(d.words.size(), 0);
            lane_words[l].resize(std::max<size_t>(lane_words[l].size(), 1));
            in[l] = lane_words[l].data();
            out[l] = i < fuzz_lanes ? r.out[i].data() : phantom_out[l].data();
        }
        r.quad_hits.push_back(interp.run_quad(in, uniforms, out));
    }
    return r;
}

struct Judge {
    const ir::Program& program;  // unoptimised, for output layout
    const LaneData& lanes;
    std::string report;
    int failures = 0;

    void fail(const std::string& what) {
        if (++failures <= 6) report += what + "\n";
    }

    std::string lane_inputs(int lane) const {
        std::string s;
        for (const ir::Slot& in : program.inputs) {
            s += "      " + in.name + " =";
            for (int c = 0; c < (in.packed ? 1 : in.width); ++c) {
                const uint32_t w = lanes.words[in.word + c][lane];
                s += in.packed ? " " + std::to_string(w & 0xffff) + "," + std::to_string(w >> 16)
                               : " " + describe(std::bit_cast<float>(w));
            }
            s += "\n";
        }
        return s;
    }

    // Judges lane `lane`'s component values (got[c], in Interpreter order) against the shadow.
    void lane(const std::string& who, int lane, const std::vector<double>& got, const Shadow& s) {
        if (s.tainted[lane]) return;
        int comp = 0;
        for (size_t k = 0; k < program.outputs.size(); ++k) {
            const ir::Slot& slot = program.outputs[k];
            for (int c = 0; c < slot.width; ++c, ++comp) {
                const Approx& a = s.out[lane][comp];
                if (allowed(got[comp], a, slot.packed)) continue;
                fail("  " + who + ": lane " + std::to_string(lane) + ", output " + std::to_string(k) + " component " +
                     std::to_string(c) + (slot.packed ? " (packed u16)" : "") + ": got " + describe(got[comp]) +
                     ", allowed " + describe(a) + "\n    lane inputs:\n" + lane_inputs(lane));
            }
        }
    }
};

// Runs `k` once (mask or none) and judges it; returns false after a failure.
inline bool check_kernel(const jit::Kernel& k, const std::string& who, const LaneData& d, const float* uniforms,
                         const std::vector<uint32_t>* mask, const Shadow& s, Judge& judge) {
    const ir::Program& p = judge.program;
    constexpr int guard = 16;
    const int out_words = p.output_words();
    std::vector<std::vector<float>> in(d.words.size()), out(out_words);
    std::vector<const float*> in_ptrs;
    std::vector<float*> out_ptrs;
    for (size_t w = 0; w < d.words.size(); ++w) {
        for (uint32_t b : d.words[w]) in[w].push_back(std::bit_cast<float>(b));
        in_ptrs.push_back(in[w].data());
    }
    for (auto& w : out) {
        w.assign(fuzz_lanes + guard, std::bit_cast<float>(sentinel));
        out_ptrs.push_back(w.data());
    }
    const uint64_t hits =
        k.run_soa(in_ptrs.data(), out_ptrs.data(), uniforms, fuzz_lanes, mask ? mask->data() : nullptr);
    const int before = judge.failures;
    auto active = [&](int l) { return !mask || ((*mask)[l / 32] >> (l % 32) & 1); };
    for (int w = 0; w < out_words; ++w)
        for (int l = 0; l < fuzz_lanes + guard; ++l)
            if ((l >= fuzz_lanes || !active(l)) && std::bit_cast<uint32_t>(out[w][l]) != sentinel) {
                judge.fail(
                    "  " + who + ": output word " + std::to_string(w) + " of " +
                    (l >= fuzz_lanes ? "lane " + std::to_string(l) + " past n" : "inactive lane " + std::to_string(l)) +
                    " was written (" + describe(out[w][l]) + ")");
                break;
            }
    uint64_t expected_hits = 0;
    bool hits_known = true;
    for (int l = 0; l < fuzz_lanes; ++l) {
        if (!active(l)) continue;
        expected_hits += s.hits[l];
        hits_known = hits_known && !s.tainted[l];
        std::vector<double> got;
        for (const ir::Slot& slot : p.outputs)
            for (int c = 0; c < slot.width; ++c) {
                const uint32_t bits = std::bit_cast<uint32_t>(out[slot.word + (slot.packed ? 0 : c)][l]);
                got.push_back(slot.packed ? static_cast<double>(bits >> (16 * c) & 0xffff)
                                          : std::bit_cast<float>(bits));
            }
        judge.lane(who, l, got, s);
    }
    if (hits_known && hits != expected_hits)
        judge.fail("  " + who + ": " + std::to_string(hits) +
                   " lanes reported at the loop limit, the interpreter has " + std::to_string(expected_hits));
    return judge.failures == before;
}

// The optimiser drops unused uniform blocks and closes up the rest (as bound by attribute), so
// the optimised program reads its registers from its own layout.
inline std::vector<float> relayout_uniforms(const ir::Program& from, const ir::Program& to,
                                            const std::vector<float>& values) {
    std::vector<float> out(to.uniform_words(), 0.0f);
    for (const ir::UniformBlock& t : to.uniforms)
        for (const ir::UniformBlock& f : from.uniforms)
            if (f.attribute == t.attribute)
                for (int k = 0; k < t.words; ++k) out[t.offset + k] = values[f.offset + k];
    return out;
}

inline std::string dump_uniforms(const std::vector<float>& u) {
    if (u.empty()) return "";
    std::string s = "uniform registers:";
    for (float f : u) s += " " + format("%.9g", f);
    return s + "\n";
}

}  // namespace detail

// Generates program `seed` and checks it as `plan` says. `repro` names the command that reruns it.
inline Result run_program(uint64_t seed, const Plan& plan, const std::string& repro) {
    using namespace detail;
    Result res;
    res.stats.programs = 1;
    Generator gen(seed);
    char name[32];
    std::snprintf(name, sizeof name, "fuzz_%016llx", static_cast<unsigned long long>(seed));
    Case c;
    std::string stage = "generating";
    ir::Program optimized;
    std::string report;
    auto finish = [&](const std::string& what) {
        res.ok = false;
        res.failure = "program " + std::string(name) + ": " + what + "\n" + report + "--- program as generated:\n" +
                      ir::print(c.program) + dump_uniforms(c.uniforms) +
                      (optimized.insts.empty() ? "" : "--- optimised:\n" + ir::print(optimized)) +
                      "reproduce: " + repro + "\n";
        return res;
    };
    try {
        c = gen.generate(name);
        res.stats.instructions = c.program.insts.size();
        stage = "verifying";
        ir::verify(c.program);
        if (plan.analytic_derivatives) {
            stage = "rewriting the derivatives";
            ir::Program q = c.program;
            if (ir::analytic_derivatives(q)) {
                ir::verify(q);
                c.program = q;  // derivative inputs are random words like the others
                res.stats.analytic = 1;
            }
        }
        std::mt19937_64 rng(seed ^ 0x1a2e5u);
        const LaneData lanes = make_lanes(c.program, rng);
        const std::vector<uint32_t> mask = make_mask(rng);
        const float* uniforms = c.uniforms.empty() ? nullptr : c.uniforms.data();
        stage = "interpreting";
        const Reference ref = interpret(c.program, lanes, uniforms);

        for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
            const std::vector<int>& widths = tier == ir::Tier::Accurate ? plan.widths : plan.fast_widths;
            if (widths.empty()) continue;
            ir::Program p = c.program;
            p.tier = tier;
            const std::string t = ir::to_string(tier);
            stage = "bounding";
            const Shadow s = shadow_run(p, lanes, uniforms);
            Judge judge{p, lanes, ""};
            // The shadow must reproduce the interpreter bit for bit (same ops in double).
            std::vector<bool> packed;
            for (const ir::Slot& o : p.outputs) packed.insert(packed.end(), o.width, o.packed);
            for (int l = 0; l < fuzz_lanes; ++l)
                for (size_t k = 0; k < ref.out[l].size(); ++k) {
                    const double a = ref.out[l][k];
                    const double b = packed[k] ? pack_u16(s.out[l][k].r) : s.out[l][k].r;
                    if (!(std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b) || (std::isnan(a) && std::isnan(b))))
                        judge.fail("  shadow evaluation: lane " + std::to_string(l) + " component " +
                                   std::to_string(k) + ": interpreter " + describe(a) + ", shadow " + describe(b));
                }
            for (int l = 0; l < fuzz_lanes; ++l) {
                ++res.stats.lanes;
                res.stats.limit_hits += s.hits[l] > 0;
                if (s.tainted[l]) {
                    ++res.stats.lanes_tainted;
                    continue;
                }
                for (const Approx& a : s.out[l]) {
                    ++res.stats.components;
                    res.stats.components_unknown += a.unknown();
                }
            }
            if (judge.failures) {
                report = judge.report;
                return finish("the bound evaluator disagrees with the interpreter (a fuzzer bug)");
            }
            stage = "optimising (" + t + ")";
            optimized = p;
            ir::optimize(optimized);
            stage = "interpreting the optimised program (" + t + ")";
            const std::vector<float> opt_registers = relayout_uniforms(p, optimized, c.uniforms);
            const float* opt_uniforms = opt_registers.empty() ? nullptr : opt_registers.data();
            const Reference opt = interpret(optimized, lanes, opt_uniforms);
            for (int l = 0; l < fuzz_lanes; ++l) judge.lane("optimised program, interpreter", l, opt.out[l], s);
            if (judge.failures) {
                report = judge.report;
                return finish("the optimised program disagrees with the unoptimised one (" + t + " tier bounds)");
            }
            std::vector<std::pair<std::string, const ir::Program*>> kernels;
            for (int w : widths) kernels.push_back({t + " w" + std::to_string(w), &optimized});
            if (plan.unoptimized_kernel && tier == ir::Tier::Accurate) kernels.push_back({t + " unoptimised", &p});
            for (size_t k = 0; k < kernels.size(); ++k) {
                const int w = k < widths.size() ? widths[k] : widths[0];
                stage = "compiling " + kernels[k].first;
                const auto kernel = jit::compile(*kernels[k].second, {.width = w});
                ++res.stats.kernels;
                res.stats.compile_ms += kernel->compile_ms;
                stage = "running " + kernels[k].first;
                const std::string who = "kernel " + kernels[k].first + " (w" + std::to_string(w) + ")";
                const float* u = kernels[k].second == &p ? uniforms : opt_uniforms;
                if (!check_kernel(*kernel, who + ", masked", lanes, u, &mask, s, judge) ||
                    !check_kernel(*kernel, who + ", no mask", lanes, u, nullptr, s, judge)) {
                    report = judge.report;
                    return finish("the kernel disagrees with the interpreter");
                }
            }
        }
    } catch (const std::exception& e) {
        return finish(stage + " threw: " + e.what());
    }
    return res;
}

}  // namespace smash::fuzz
