// Test harness for the JIT op suites: small programs built with ir::Builder, run as SoA kernels at
// one width and tier, and judged lane by lane against the double-precision interpreter under the
// bounds of docs/precision.md. Header-only: every *_test.cpp in tests/jit includes it.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "smash/ir/interpreter.hpp"
#include "smash/ir/passes.hpp"
#include "smash/ir/program.hpp"
#include "smash/jit/kernel.hpp"

namespace smash::test {

inline constexpr float inf_f = std::numeric_limits<float>::infinity();
inline constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();
inline constexpr float max_f = std::numeric_limits<float>::max();
inline constexpr double inf_d = std::numeric_limits<double>::infinity();
inline constexpr double unit_roundoff = 0x1p-24;   // u: float rounding's relative error bound
inline constexpr double half_denormal = 0x1p-150;  // rounding's absolute error bound below 2^-126

inline uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }
inline float from_bits(uint32_t b) { return std::bit_cast<float>(b); }

// ---- Configurations: every tier at every width; widths the host lacks are skipped. ----

struct Config {
    ir::Tier tier = ir::Tier::Accurate;
    int width = 4;
};

inline void PrintTo(const Config& c, std::ostream* os) { *os << ir::to_string(c.tier) << " w" << c.width; }

inline std::vector<Config> all_configs() {
    std::vector<Config> configs;
    for (ir::Tier t : {ir::Tier::Accurate, ir::Tier::Fast})
        for (int w : {4, 8, 16}) configs.push_back({t, w});
    return configs;
}

inline std::string config_name(const testing::TestParamInfo<Config>& info) {
    return std::string(ir::to_string(info.param.tier)) + "_w" + std::to_string(info.param.width);
}

class JitTest : public testing::TestWithParam<Config> {
protected:
    void SetUp() override {
        if (!jit::width_supported(GetParam().width))
            GTEST_SKIP() << "SIMD width " << GetParam().width << " is not supported on " << jit::host_cpu();
    }
    const Config& config() const { return GetParam(); }
    bool fast() const { return GetParam().tier == ir::Tier::Fast; }
};

#define SMASH_JIT_CONFIGS(Suite)                                                              \
    INSTANTIATE_TEST_SUITE_P(Configs, Suite, testing::ValuesIn(::smash::test::all_configs()), \
                             ::smash::test::config_name)

// ---- Error measures. ----

// The spacing of floats in x's binade: 2^(e-23) for normal x, 2^-149 for zeros and denormals, and
// the spacing at FLT_MAX for infinities (a reference beyond the float range).
inline double ulp_of(float x) {
    const float a = std::fabs(x);
    if (std::isinf(a)) return 0x1p104;
    if (a < 0x1p-126f) return 0x1p-149;
    return std::ldexp(1.0, std::ilogb(a) - 23);
}

// |got - ref|. An infinite result against a finite reference counts as 2^128, the value from which
// float rounding overflows; one that matches the reference's rounding (both the same infinity) is 0.
inline double abs_error(float got, double ref) {
    if (std::isnan(got) || std::isnan(ref)) return std::isnan(got) && std::isnan(ref) ? 0 : inf_d;
    if (got == static_cast<float>(ref)) return std::isinf(got) ? 0 : std::fabs(got - ref);
    if (std::isinf(ref)) return inf_d;
    const double g = std::isinf(got) ? std::copysign(0x1p128, got) : got;
    return std::fabs(g - ref);
}

// ULP error |f - ref| / ulp(float(ref)); matching NaNs and infinities are exact, a NaN against a
// number is infinitely wrong.
inline double ulp_error(float got, double ref) {
    if (std::isnan(got) || std::isnan(ref)) return std::isnan(got) && std::isnan(ref) ? 0 : inf_d;
    return abs_error(got, ref) / ulp_of(static_cast<float>(ref));
}

// What one output component of one lane may deviate by.
struct Allowed {
    enum Kind { Exact, Bounded, Unchecked } kind = Exact;
    double ulps = 0;  // allowed |got - ref| is max(ulps * ulp_of(float(ref)), abs)
    double abs = 0;
};
// Bit-exact: the float rounding of the reference, the sign of zero included (NaN matches NaN).
inline Allowed exact() { return {}; }
inline Allowed within_ulps(double u) { return {Allowed::Bounded, u, 0}; }
inline Allowed within_abs(double a) { return {Allowed::Bounded, 0, a}; }
inline Allowed unchecked() { return {Allowed::Unchecked, 0, 0}; }

// The bound of output component `component` of a lane, from the lane's input words and reference.
using BoundFn = std::function<Allowed(const float* args, int component, double ref)>;

struct Verdict {
    bool ok = true;
    double ulp = 0;    // ulp_error
    double ratio = 0;  // error / allowed error (0 for exact matches)
};

inline Verdict judge(float got, double ref, const Allowed& a) {
    Verdict v;
    v.ulp = ulp_error(got, ref);
    if (a.kind == Allowed::Unchecked) return v;
    if (std::isnan(got) || std::isnan(ref)) {
        v.ok = std::isnan(got) && std::isnan(ref);
    } else if (a.kind == Allowed::Exact) {
        v.ok = bits(got) == bits(static_cast<float>(ref));
    } else {
        const double err = abs_error(got, ref);
        const double allowed = std::max(a.ulps * ulp_of(static_cast<float>(ref)), a.abs);
        v.ok = err <= allowed;
        v.ratio = err == 0 ? 0 : allowed > 0 ? err / allowed : inf_d;
    }
    if (!v.ok) v.ratio = std::max(v.ratio, 1.0);
    return v;
}

// ---- Inputs. ----

// A batch of lanes in SoA form: word(k)[i] is input word k of lane i.
class Lanes {
public:
    explicit Lanes(int words) : words_(words) {}

    void add(const std::vector<float>& lane) {
        EXPECT_EQ(lane.size(), words_.size()) << "a lane needs one value per input word";
        for (size_t k = 0; k < words_.size(); ++k) words_[k].push_back(lane[k]);
    }
    void add_all(const Lanes& other) {
        for (size_t i = 0; i < other.size(); ++i) add(other.lane(i));
    }
    size_t size() const { return words_.empty() ? 0 : words_[0].size(); }
    int word_count() const { return static_cast<int>(words_.size()); }
    const std::vector<float>& word(int k) const { return words_[k]; }
    std::vector<float> lane(size_t i) const {
        std::vector<float> v(words_.size());
        for (size_t k = 0; k < words_.size(); ++k) v[k] = words_[k][i];
        return v;
    }
    std::vector<const float*> pointers() const {
        std::vector<const float*> p;
        for (const auto& w : words_) p.push_back(w.data());
        return p;
    }

private:
    std::vector<std::vector<float>> words_;
};

class Random {
public:
    explicit Random(uint64_t seed) : rng_(seed) {}

    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    bool chance(double p) { return uniform(0, 1) < p; }
    // Any bit pattern: every sign, binade, denormal, infinity and NaN.
    float any_bits() { return from_bits(static_cast<uint32_t>(rng_())); }
    // Any finite float.
    float any_finite() {
        for (;;)
            if (float f = any_bits(); std::isfinite(f)) return f;
    }
    // Magnitude 2^[lo_exp, hi_exp] with a uniform mantissa (denormal below 2^-126), random sign
    // unless `positive`.
    float log_uniform(int lo_exp, int hi_exp, bool positive = false) {
        const float m = static_cast<float>(std::ldexp(uniform(1, 2), integer(lo_exp, hi_exp)));
        return positive || chance(0.5) ? m : -m;
    }
    // A float drawn uniformly among the bit patterns of [lo, hi] (0 <= lo <= hi): each binade as
    // often as its share of floats, denormals included; random sign unless `positive`.
    float bits_in(float lo, float hi, bool positive = true) {
        const uint32_t b = std::uniform_int_distribution<uint32_t>(bits(lo), bits(hi))(rng_);
        return positive || chance(0.5) ? from_bits(b) : -from_bits(b);
    }
    template <class T>
    const T& pick(const std::vector<T>& v) {
        return v[static_cast<size_t>(integer(0, static_cast<int>(v.size()) - 1))];
    }

private:
    std::mt19937_64 rng_;
};

// Special and boundary values every op meets: signed zeros, infinities, NaN, denormals, the edges of
// the normal range, huge and tiny magnitudes, and the arguments of docs/precision.md's stress cases.
inline std::vector<float> edge_values() {
    return {0.0f,      -0.0f,      inf_f,  -inf_f,  nan_f,       1e-40f, -1e-40f, 0x1p-149f,  -0x1p-149f,
            0x1p-126f, -0x1p-126f, 1e-30f, -1e-30f, 1e30f,       -1e30f, max_f,   -max_f,     1.0f,
            -1.0f,     0.5f,       -0.5f,  2.0f,    3.0f,        -3.0f,  0.1f,    1.5f,       -2.5f,
            88.8f,     -104.0f,    128.0f, 200.0f,  3.14159274f, 1e4f,   1e6f,    16777216.0f};
}

// Every combination of `values` for `arity` scalar operands.
inline Lanes grid(const std::vector<float>& values, int arity) {
    Lanes lanes(arity);
    size_t total = 1;
    for (int k = 0; k < arity; ++k) total *= values.size();
    for (size_t i = 0; i < total; ++i) {
        std::vector<float> lane(arity);
        size_t rest = i;
        for (int k = 0; k < arity; ++k, rest /= values.size()) lane[k] = values[rest % values.size()];
        lanes.add(lane);
    }
    return lanes;
}

// ---- Programs. ----

// An empty program whose inputs and outputs are Param slots of the given widths, packed words
// consecutively in declaration order.
inline ir::Program make_program(const std::string& name, const std::vector<int>& inputs,
                                const std::vector<int>& outputs) {
    ir::Program p;
    p.name = name;
    int word = 0;
    for (size_t k = 0; k < inputs.size(); ++k) {
        p.inputs.push_back(
            {"in" + std::to_string(k), ir::Semantic::Param, static_cast<uint8_t>(inputs[k]), false, word});
        word += inputs[k];
    }
    word = 0;
    for (size_t k = 0; k < outputs.size(); ++k) {
        p.outputs.push_back(
            {"out" + std::to_string(k), ir::Semantic::Param, static_cast<uint8_t>(outputs[k]), false, word});
        word += outputs[k];
    }
    return p;
}

// out = op(in0, in1, in2) on scalars, one input word per operand.
inline ir::Program elementwise_program(ir::Op op) {
    const int arity = ir::op_arity(op);
    ir::Program p = make_program(std::string(ir::op_name(op)), std::vector<int>(arity, 1), {1});
    ir::Builder b(p);
    ir::ValueId args[3] = {};
    for (int k = 0; k < arity; ++k) args[k] = b.input(k);
    ir::ValueId r = arity == 1   ? b.unary(op, args[0])
                    : arity == 2 ? b.binary(op, args[0], args[1])
                                 : b.ternary(op, args[0], args[1], args[2]);
    b.output(0, r);
    return p;
}

// ---- Running. ----

// Runs `k` on `in` (n = in.size() lanes) and returns output word k's n values. Each output array
// carries guard lanes after n filled with a sentinel, which the tail mask must leave untouched.
inline std::vector<std::vector<float>> run_kernel(const jit::Kernel& k, const Lanes& in,
                                                  const float* uniforms = nullptr, const uint32_t* mask = nullptr) {
    constexpr size_t guard = 16;
    constexpr uint32_t sentinel = 0x7fa5a5a5u;
    const size_t n = in.size();
    std::vector<std::vector<float>> out(k.program.output_words(), std::vector<float>(n + guard, from_bits(sentinel)));
    std::vector<float*> out_ptrs;
    for (auto& w : out) out_ptrs.push_back(w.data());
    const std::vector<const float*> in_ptrs = in.pointers();
    k.run_soa(in_ptrs.data(), out_ptrs.data(), uniforms, n, mask);
    for (size_t w = 0; w < out.size(); ++w) {
        size_t touched = 0;
        for (size_t i = n; i < n + guard; ++i) touched += bits(out[w][i]) != sentinel;
        EXPECT_EQ(touched, 0u) << "output word " << w << ": the kernel wrote past lane n = " << n;
        out[w].resize(n);
    }
    return out;
}

// The interpreter's double results: ref[c][i] is output component c (Interpreter order) of lane i.
inline std::vector<std::vector<double>> run_reference(const ir::Program& p, const Lanes& in,
                                                      const float* uniforms = nullptr) {
    const ir::Interpreter interp(p);
    const int comps = interp.output_components();
    std::vector<std::vector<double>> ref(comps, std::vector<double>(in.size()));
    std::vector<uint32_t> words(std::max(in.word_count(), 1));
    std::vector<double> out(comps);
    for (size_t i = 0; i < in.size(); ++i) {
        for (int k = 0; k < in.word_count(); ++k) words[k] = bits(in.word(k)[i]);
        interp.run(words.data(), uniforms, out.data());
        for (int c = 0; c < comps; ++c) ref[c][i] = out[c];
    }
    return ref;
}

inline std::string describe(float f) {
    char s[64];
    std::snprintf(s, sizeof s, "%.9g (%a)", f, f);
    return s;
}

struct Stats {
    size_t checked = 0, failures = 0;
    double max_ulp = 0;    // over checked components whose error is finite
    double max_ratio = 0;  // worst error as a fraction of its bound
};

struct Checked {
    Stats stats;
    std::vector<std::vector<float>> got;   // [output word][lane]
    std::vector<std::vector<double>> ref;  // [output component][lane]
    std::vector<int> word_of_component;    // output component -> output word
};

// Compiles `p` for `c` (tier and width), runs it on `lanes` (padded so that n is no multiple of any
// width, which exercises the tail mask) and judges every output component of every lane with
// `bound` against the interpreter running the unoptimised program. Reports the first failing
// lanes with their operands and prints the worst error as one summary line.
inline Checked check_program(ir::Program p, const Config& c, Lanes lanes, const BoundFn& bound,
                             const float* uniforms = nullptr) {
    Checked r;
    p.tier = c.tier;
    if (lanes.size() % 4 == 0) lanes.add(lanes.lane(0));
    r.ref = run_reference(p, lanes, uniforms);
    ir::Program optimized = p;
    ir::optimize(optimized);
    const auto kernel = jit::compile(optimized, {.width = c.width});
    EXPECT_EQ(kernel->width, c.width);
    r.got = run_kernel(*kernel, lanes, uniforms);
    for (const ir::Slot& s : p.outputs) {
        EXPECT_FALSE(s.packed) << "check_program judges float outputs; packed words have their own test";
        for (int k = 0; k < s.width; ++k) r.word_of_component.push_back(s.word + k);
    }
    const std::string label = p.name + " " + ir::to_string(c.tier) + " w" + std::to_string(c.width);
    for (size_t i = 0; i < lanes.size(); ++i) {
        const std::vector<float> args = lanes.lane(i);
        for (size_t comp = 0; comp < r.ref.size(); ++comp) {
            const double ref = r.ref[comp][i];
            const Allowed allowed = bound(args.data(), static_cast<int>(comp), ref);
            if (allowed.kind == Allowed::Unchecked) continue;
            const float got = r.got[r.word_of_component[comp]][i];
            const Verdict v = judge(got, ref, allowed);
            ++r.stats.checked;
            if (std::isfinite(v.ulp)) r.stats.max_ulp = std::max(r.stats.max_ulp, v.ulp);
            r.stats.max_ratio = std::max(r.stats.max_ratio, v.ratio);
            if (v.ok) continue;
            if (++r.stats.failures <= 8) {
                std::string operands;
                for (float a : args) operands += "\n    operand " + describe(a);
                ADD_FAILURE() << label << ", lane " << i << ", component " << comp << operands << "\n    got "
                              << describe(got) << "\n    ref " << describe(static_cast<float>(ref)) << " = " << ref
                              << "\n    error " << v.ulp << " ulp (allowed "
                              << (allowed.kind == Allowed::Exact
                                      ? std::string("exact")
                                      : std::to_string(allowed.ulps) + " ulp or abs " + std::to_string(allowed.abs))
                              << ")";
            }
        }
    }
    EXPECT_EQ(r.stats.failures, 0u) << label << ": " << r.stats.failures << " of " << r.stats.checked
                                    << " components out of bound";
    EXPECT_GT(r.stats.checked, 0u) << label << ": nothing was checked";
    std::printf("[ precision] %-22s max %10.4g ulp, %6.3f of bound, %zu components\n", label.c_str(), r.stats.max_ulp,
                r.stats.max_ratio, r.stats.checked);
    return r;
}

// Compiles `p` for `c` and returns its output words for the lanes (for explicit expected values).
inline std::vector<std::vector<float>> run_program(ir::Program p, const Config& c, const Lanes& lanes,
                                                   const float* uniforms = nullptr) {
    p.tier = c.tier;
    ir::optimize(p);
    return run_kernel(*jit::compile(p, {.width = c.width}), lanes, uniforms);
}

}  // namespace smash::test
