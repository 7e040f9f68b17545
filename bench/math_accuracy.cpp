// How accurate and how fast is each math op in each precision tier? For every math op and both
// tiers: the worst ULP error of the JIT kernel against the double-precision interpreter at every
// SIMD width the host runs (4, 8, 16 lanes: the widths lower some ops differently), and the worst
// absolute error, over the op's domain (2^20 samples by default, `--samples N` for more: random
// bit patterns over the whole domain, random values spread over its binades, and its edges),
// beside docs/precision.md's bound and the worst error as a fraction of it, and the throughput of a
// one-op kernel at the host's width in ns per element, with the accurate/fast time ratio. One table, so that error and
// speed read side by side; timing uses a plain clock (best of several runs) rather than Google Benchmark, whose output
// would split the table.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "smash/ir/interpreter.hpp"
#include "smash/ir/passes.hpp"
#include "smash/ir/program.hpp"
#include "smash/jit/kernel.hpp"

using namespace smash;
using ir::Op;

namespace {

size_t samples = size_t{1} << 20;        // per domain, for the error columns (--samples)
constexpr size_t timed_lanes = 1 << 14;  // per kernel call: inputs and outputs stay in L2
constexpr double u = 0x1p-24;

// ---- Error measures, as in tests/jit/op_harness.hpp. ----

// The spacing of floats in x's binade (2^-149 for zeros and denormals).
double ulp_of(float x) {
    const float a = std::fabs(x);
    if (std::isinf(a)) return 0x1p104;
    if (a < 0x1p-126f) return 0x1p-149;
    return std::ldexp(1.0, std::ilogb(a) - 23);
}

// |got - ref|; an infinite result that matches the rounding of the reference is exact, one against
// a finite reference counts from 2^128; NaN against a number is infinitely wrong.
double abs_error(float got, double ref) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (std::isnan(got) || std::isnan(ref)) return std::isnan(got) && std::isnan(ref) ? 0 : inf;
    if (got == static_cast<float>(ref)) return std::isinf(got) ? 0 : std::fabs(got - ref);
    if (std::isinf(ref)) return inf;
    return std::fabs((std::isinf(got) ? std::copysign(0x1p128, got) : got) - ref);
}

class Random {
public:
    explicit Random(uint64_t seed) : rng_(seed) {}
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    // Magnitude 2^[lo, hi] with a uniform mantissa, random sign unless `positive`.
    float binades(int lo, int hi, bool positive = false) {
        const float m = static_cast<float>(std::ldexp(uniform(1, 2), integer(lo, hi)));
        return positive || integer(0, 1) ? m : -m;
    }
    // A float drawn uniformly among the bit patterns of [lo, hi] (0 <= lo <= hi): every binade of
    // the range as often as its share of floats, denormals included. Random sign unless `positive`.
    float bits_in(float lo, float hi, bool positive = true) {
        const auto b =
            std::uniform_int_distribution<uint32_t>(std::bit_cast<uint32_t>(lo), std::bit_cast<uint32_t>(hi))(rng_);
        const float f = std::bit_cast<float>(b);
        return positive || integer(0, 1) ? f : -f;
    }
    template <class T>
    const T& pick(const std::vector<T>& v) {
        return v[static_cast<size_t>(integer(0, static_cast<int>(v.size()) - 1))];
    }

private:
    std::mt19937_64 rng_;
};

// ---- The rows: an op on one domain, with both tiers' bounds. ----

struct Bound {
    const char* text;                                     // as docs/precision.md states it
    std::function<double(const float*, double)> allowed;  // |error| allowed for (operands, reference)
};

Bound ulps(const char* text, double n) {
    return {text, [n](const float*, double ref) { return n * ulp_of(static_cast<float>(ref)); }};
}
Bound absolute(const char* text, double a) {
    return {text, [a](const float*, double) { return a; }};
}

using Sampler = std::function<void(Random&, float*)>;  // writes one lane's input words

struct Row {
    const char* op;
    const char* domain;
    ir::Program program;
    int in_words;
    Sampler sample;
    Bound bound[2];  // accurate, fast
    // The inputs timed, where they differ from `sample`'s: operands and results in the normal range,
    // since denormal operands cost extra cycles on most CPUs, whichever the tier.
    Sampler timing = {};
};

ir::Program program(Op op, int n = 0) {
    ir::Program p;
    p.name = std::string(ir::op_name(op));
    const int args = n > 0 ? (op == Op::Dot ? 2 : 1) : ir::op_arity(op);
    const auto width = static_cast<uint8_t>(n > 0 ? n : 1);
    for (int k = 0; k < args; ++k)
        p.inputs.push_back({"in" + std::to_string(k), ir::Semantic::Param, width, false, k * width});
    p.outputs.push_back({"out", ir::Semantic::Param, op == Op::Normalize ? width : uint8_t{1}, false, 0});
    ir::Builder b(p);
    b.output(0, args == 1 ? b.unary(op, b.input(0)) : b.binary(op, b.input(0), b.input(1)));
    return p;
}

// One of `parts` per lane, chosen at random: a domain swept several ways at once.
Sampler mix(std::vector<Sampler> parts) {
    return [=](Random& g, float* a) { g.pick(parts)(g, a); };
}
// One of `values` per lane: the edges of a domain, drawn as often as any other part of a mix.
Sampler edges(std::vector<float> values) {
    return [=](Random& g, float* a) { a[0] = g.pick(values); };
}
// Positive magnitudes 2^[lo, hi], optionally leaving out [0.5, 2].
Sampler positive(int lo, int hi, bool outside_unit = false) {
    return [=](Random& g, float* a) {
        do a[0] = g.binades(lo, hi, true);
        while (outside_unit && a[0] >= 0.5f && a[0] <= 2.0f);
    };
}
// Random bit patterns of [lo, hi] (0 <= lo <= hi), optionally leaving out [0.5, 2]; either sign
// unless `positive`.
Sampler bit_patterns(float lo, float hi, bool positive = true, bool outside_unit = false) {
    return [=](Random& g, float* a) {
        do a[0] = g.bits_in(lo, hi, positive);
        while (outside_unit && std::fabs(a[0]) >= 0.5f && std::fabs(a[0]) <= 2.0f);
    };
}
// Random bit patterns of [lo, hi] for lo < 0 < hi: either side as often as its share of floats.
Sampler signed_bit_patterns(float lo, float hi) {
    return [=](Random& g, float* a) {
        const double negative = std::bit_cast<uint32_t>(-lo), all = negative + std::bit_cast<uint32_t>(hi);
        a[0] = g.uniform(0, all) < negative ? -g.bits_in(0, -lo) : g.bits_in(0, hi);
    };
}
Sampler uniform(double lo, double hi) {
    return [=](Random& g, float* a) { a[0] = static_cast<float>(g.uniform(lo, hi)); };
}
// Half uniform on [lo, hi], half on [-1, 1].
Sampler uniform_and_unit(double lo, double hi) {
    return
        [=](Random& g, float* a) { a[0] = static_cast<float>(g.integer(0, 1) ? g.uniform(lo, hi) : g.uniform(-1, 1)); };
}
// Either sign, |x| log-uniform on [lo, hi].
Sampler log_uniform(double lo, double hi) {
    return [=](Random& g, float* a) {
        const double x = std::exp(g.uniform(std::log(lo), std::log(hi)));
        a[0] = static_cast<float>(g.integer(0, 1) ? x : -x);
    };
}
// Both operands of either sign in 2^[lo, hi].
Sampler pair(int lo, int hi) {
    return [=](Random& g, float* a) { a[0] = g.binades(lo, hi), a[1] = g.binades(lo, hi); };
}
// pow's operands with t = y log2|x| drawn uniformly from [t_lo, t_hi] (so [-149, -126] gives
// denormal results): a base of random bits in [2^-149, FLT_MAX] away from 1 (|log2 x| >= 2^-6) and
// the exponent y = t / log2 x, or, with `negative`, a negative base in 2^[-20, 7] and an integer y.
Sampler pow_operands(double t_lo, double t_hi, bool negative = false) {
    return [=](Random& g, float* a) {
        for (;;) {
            const double t = g.uniform(t_lo, t_hi);
            float x, y;
            if (negative) {
                x = g.binades(-20, 7, true);
                y = static_cast<float>(std::nearbyint(t / std::log2(x)));
                x = -x;
            } else {
                x = g.bits_in(0x1p-149f, std::numeric_limits<float>::max());
                if (std::fabs(std::log2(x)) < 0x1p-6) continue;
                y = static_cast<float>(t / std::log2(x));
            }
            const double r = y * std::log2(std::fabs(static_cast<double>(x)));
            if (!std::isfinite(y) || y == 0 || r < t_lo - 1 || r > t_hi + 1) continue;
            a[0] = x, a[1] = y;
            return;
        }
    };
}
// pow's timed operands: x in 2^[-20, 7], y uniform on [-40, 40], results in the normal range.
Sampler pow_timing() {
    return [](Random& g, float* a) {
        for (;;) {
            a[0] = g.binades(-20, 7, true), a[1] = static_cast<float>(g.uniform(-40, 40));
            if (std::fabs(a[1] * std::log2(a[0])) < 126) return;
        }
    };
}
// pow's operands near 1 with huge exponents, and random bits of either operand with |t| < 126.
Sampler pow_wide() {
    return mix({[](Random& g, float* a) {
                    a[0] = static_cast<float>(1 + std::ldexp(g.uniform(-1, 1), -g.integer(2, 23)));
                    a[1] =
                        static_cast<float>(g.uniform(-1, 1) * 60 / std::max(std::fabs(std::log2(double(a[0]))), 1e-9));
                },
                [](Random& g, float* a) {
                    for (;;) {
                        a[0] = g.bits_in(0x1p-149f, std::numeric_limits<float>::max());
                        a[1] = g.bits_in(0, 1e4f, false);
                        if (std::fabs(a[1] * std::log2(double(a[0]))) < 126) return;
                    }
                }});
}
// Three components of one binade 2^[e-4, e+4], e uniform on [lo, hi]: with lo = -149, hi = 127,
// |v|^2 under- or overflows in float for many; or (`any`) three independent random bit patterns.
Sampler vector3(int lo, int hi, bool any = false) {
    return [=](Random& g, float* a) {
        const int e = g.integer(lo, hi);
        for (int k = 0; k < 3; ++k)
            a[k] = any && g.integer(0, 1) ? g.bits_in(0, std::numeric_limits<float>::max(), false)
                                          : g.binades(std::max(e - 4, -149), std::min(e + 4, 127));
    };
}
// Noise points: n components uniform over two periods on either side of 0, or near the lattice
// planes (where the fade's derivatives vanish), or random bits up to 2^23 (where fractions end).
Sampler noise_points(int n) {
    return [=](Random& g, float* a) {
        const int kind = g.integer(0, 2);
        for (int k = 0; k < n; ++k)
            a[k] = kind == 0   ? static_cast<float>(g.uniform(-512, 512))
                   : kind == 1 ? static_cast<float>(g.integer(-300, 300) + g.uniform(-1e-3, 1e-3))
                               : g.bits_in(0, 0x1p23f, false);
    };
}

// Noise's timed points: uniform over two periods.
Sampler noise_timing(int n) {
    return [=](Random& g, float* a) {
        for (int k = 0; k < n; ++k) a[k] = static_cast<float>(g.uniform(-512, 512));
    };
}

std::vector<Row> rows() {
    const double pi = std::numbers::pi;
    constexpr float max_f = std::numeric_limits<float>::max();
    std::vector<Row> r;
    auto add = [&](const char* op, const char* domain, ir::Program p, int words, Sampler s, Bound accurate, Bound fast,
                   Sampler timing = {}) {
        r.push_back(
            {op, domain, std::move(p), words, std::move(s), {std::move(accurate), std::move(fast)}, std::move(timing)});
    };
    const auto ulp_ref = [](double ref) { return ulp_of(static_cast<float>(ref)); };

    const Bound div_fast = {"<= 2.5 ulp, |y| in [2^-126, 2^126]", [=](const float* a, double ref) {
                                const float y = std::fabs(a[1]);
                                return y >= 0x1p-126f && y <= 0x1p126f ? 2.5 * ulp_ref(ref) : 0x1p128;
                            }};
    add("div", "|x|,|y| in 2^[-126,126]", program(Op::Div), 2, pair(-126, 126), ulps("correctly rounded", 0.5),
        div_fast, pair(-60, 60));
    const Sampler positive_floats = mix({positive(-149, 127), bit_patterns(0x1p-149f, max_f),
                                         edges({0x1p-149f, 0x1p-126f, 0x1.fffffep-127f, 1.0f, 0x1.fffffep0f, max_f})});
    add("sqrt", "x in [2^-149, FLT_MAX]", program(Op::Sqrt), 1, positive_floats, ulps("correctly rounded", 0.5),
        ulps("<= 3 ulp", 3), positive(-120, 120));
    add("rsqrt", "x in [2^-149, FLT_MAX]", program(Op::Rsqrt), 1, positive_floats, ulps("<= 1.5 ulp", 1.5),
        ulps("<= 2 ulp", 2), positive(-120, 120));

    const Bound exp_fast = {"<= 3 + 2|x| ulp",
                            [=](const float* a, double ref) { return (3 + 2 * std::fabs(a[0])) * ulp_ref(ref); }};
    // Uniform over the whole range, near 0 (results near 1), denormal results, and random bits.
    add("exp", "[-104, 89]", program(Op::Exp), 1,
        mix({uniform(-104, 89), uniform(-1, 1), uniform(-104, -87.33), signed_bit_patterns(-104, 89),
             edges({88.7228241f, -87.3365479f, -103.278931f, -103.972084f, 0x1p-149f, -0x1p-149f})}),
        ulps("<= 1 ulp", 1), exp_fast, uniform_and_unit(-87, 88));
    add("exp2", "[-151, 129]", program(Op::Exp2), 1,
        mix({uniform(-151, 129), uniform(-1, 1), uniform(-151, -126), signed_bit_patterns(-151, 129),
             edges({127.999992f, -126.0f, -149.0f, -149.5f, -150.0f, 0x1p-149f, -0x1p-149f})}),
        ulps("<= 1 ulp", 1), exp_fast, uniform_and_unit(-126, 127));

    for (Op op : {Op::Log, Op::Log2}) {
        const char* name = op == Op::Log ? "log" : "log2";
        add(name, "x in [0.5, 2]", program(op), 1, mix({uniform(0.5, 2), bit_patterns(0.5f, 2.0f)}),
            ulps("<= 1 ulp", 1), absolute("< 2^-21 absolute", 0x1p-21), uniform(0.5, 2));
        add(name, "x in [2^-149, FLT_MAX] \\ [0.5,2]", program(op), 1,
            mix({positive(-149, 127, true), bit_patterns(0x1p-149f, max_f, true, true),
                 edges({0x1p-149f, 0x1p-126f, 0x1.fffffep-127f, 0x1.fffffep-2f, 0x1.000002p1f, max_f})}),
            ulps("<= 1 ulp", 1), ulps("<= 3 ulp", 3), positive(-126, 127, true));
    }

    // pow's fast bound, "as exp2(y log2 x)", is the test's model (tests/jit/ops_math_test.cpp): the
    // fast log2's error times |y| and the product's rounding, through exp2, plus exp2's own error.
    const Bound pow_fast = {"as exp2(y log2 x)", [=](const float* a, double ref) {
                                const double x = std::fabs(a[0]), y = a[1], l = std::log2(x), t = y * l;
                                const double log_error = x >= 0.5 && x <= 2 ? 0x1p-21 : 3 * ulp_ref(l);
                                const double dt = std::fabs(y) * log_error + std::fabs(t) * u;
                                const double through_exp2 = std::expm1(std::numbers::ln2 * dt) * 0x1p24;
                                return (3 + 2 * std::fabs(t) + through_exp2) * ulp_ref(ref);
                            }};
    add("pow", "t = y log2 x in [-126, 128)", program(Op::Pow), 2, pow_operands(-126, 127.99), ulps("<= 1 ulp", 1),
        pow_fast, pow_timing());
    add("pow", "t in [-150, -126): denormal", program(Op::Pow), 2, pow_operands(-150, -126), ulps("<= 1 ulp", 1),
        pow_fast, pow_timing());
    add("pow", "x near 1, random bits, |t|<126", program(Op::Pow), 2, pow_wide(), ulps("<= 1 ulp", 1), pow_fast,
        pow_timing());
    add("pow", "-x, integer y", program(Op::Pow), 2, pow_operands(-126, 127.99, true), ulps("<= 1 ulp", 1), pow_fast);

    for (Op op : {Op::Sin, Op::Cos}) {
        const char* name = op == Op::Sin ? "sin" : "cos";
        add(name, "[-pi, pi]", program(op), 1, mix({uniform(-pi, pi), signed_bit_patterns(-3.14159274f, 3.14159274f)}),
            ulps("<= 1 ulp", 1), absolute("<= 2^-11 absolute", 0x1p-11), uniform(-pi, pi));
        const Bound outside = {"<= |x| 2^-12 absolute",
                               [](const float* a, double) { return std::fabs(a[0]) * 0x1p-12; }};
        add(name, "pi < |x| < 2^22", program(op), 1,
            mix({log_uniform(pi, 0x1p22), bit_patterns(3.14159274f, 0x1p22f, false)}), ulps("<= 1 ulp", 1), outside,
            log_uniform(pi, 0x1p20));
        // The fast tier's reduction ends at 2^22 (jit/fast_math.cpp): beyond, results are 0 or +-1.
        add(name, "|x| in [2^22, FLT_MAX]", program(op), 1, bit_patterns(0x1p22f, max_f, false), ulps("<= 1 ulp", 1),
            outside);
    }

    // Geometry at width 3.
    add("normalize", "vec3, 2^[e-4,e+4] or bits", program(Op::Normalize, 3), 3, vector3(-149, 127, true),
        ulps("<= 2.5 ulp", 2.5), ulps("<= 4 ulp", 4), vector3(-50, 50));
    // length's bound is the test's model (tests/jit/ops_geometry_test.cpp): the sum's gamma_n
    // halved by sqrt, sqrt's rounding (the fast sqrt's 3 ULP), a denormal result's rounding.
    const auto length_bound = [=](double sqrt_ulps, double sum_ulps) {
        return [=](const float*, double ref) {
            return (sqrt_ulps + sum_ulps + (std::fabs(ref) < 0x1p-126 ? 0.5 : 0)) * ulp_ref(ref);
        };
    };
    add("length", "vec3, 2^[e-4,e+4] or bits", program(Op::Length, 3), 3, vector3(-149, 127, true),
        {"<= 2 ulp (gamma_3 / 2 + 0.5)", length_bound(0.5, 1.5)}, {"<= 6 ulp (gamma_3 + 3)", length_bound(3, 3)},
        vector3(-50, 50));
    const auto dot_bound = [](double factor) {
        return [=](const float* a, double) {
            double sum = 0;
            for (int k = 0; k < 3; ++k) sum += std::fabs(static_cast<double>(a[k]) * a[3 + k]);
            return factor * 3 * u / (1 - 3 * u) * sum * (1 + 0x1p-40) + 3 * 0x1p-150;
        };
    };
    const Sampler vectors = [](Random& g, float* a) {
        for (int k = 0; k < 6; ++k) a[k] = g.binades(-20, 20);
    };
    add("dot", "vec3 . vec3, 2^[-20,20]", program(Op::Dot, 3), 6, vectors, {"gamma_3 sum|x_i y_i|", dot_bound(1)},
        {"2 gamma_3 sum|x_i y_i|", dot_bound(2)});
    // Noise against the double-precision run of the same algorithm (ir::reference_noise).
    add("noise", "vec3, |p_i| < 512 or bits", program(Op::Noise, 3), 3, noise_points(3),
        absolute("<= 2^-20 absolute", 0x1p-20), absolute("<= 2^-11 absolute", 0x1p-11), noise_timing(3));
    add("noise", "vec4, |p_i| < 512 or bits", program(Op::Noise, 4), 4, noise_points(4),
        absolute("<= 2^-20 absolute", 0x1p-20), absolute("<= 2^-11 absolute", 0x1p-11), noise_timing(4));
    return r;
}

// ---- Measuring. ----

// The widths measured: every one the host runs (they lower rsqrt, normalize and the fast tier's
// range reductions differently).
std::vector<int> widths() {
    std::vector<int> w;
    for (int width : {4, 8, 16})
        if (jit::width_supported(width)) w.push_back(width);
    return w;
}

struct Measured {
    double max_ulp[3] = {0, 0, 0};     // per width, in the order of widths()
    double max_abs = 0, of_bound = 0;  // over all widths
};

std::shared_ptr<const jit::Kernel> compile(const ir::Program& source, ir::Tier tier, int width = jit::host_width()) {
    ir::Program p = source;
    p.tier = tier;
    ir::optimize(p);
    return jit::compile(p, {.width = width});
}

// Nanoseconds per element of each kernel over `timed_lanes` lanes of `in`: the best of 41 runs of
// about a millisecond each, the kernels' runs interleaved, so that a busy machine slows them alike
// and the best runs are the unloaded ones.
std::vector<double> ns_per_element(const std::vector<const jit::Kernel*>& kernels, const std::vector<const float*>& in,
                                   const std::vector<float*>& out) {
    using clock = std::chrono::steady_clock;
    std::vector<int> calls(kernels.size(), 1);
    for (size_t k = 0; k < kernels.size(); ++k)
        for (;;) {
            const auto t0 = clock::now();
            for (int i = 0; i < calls[k]; ++i) kernels[k]->run_soa(in.data(), out.data(), nullptr, timed_lanes);
            if (clock::now() - t0 > std::chrono::microseconds(1000)) break;
            calls[k] *= 2;
        }
    std::vector<double> best(kernels.size(), 1e30);
    for (int rep = 0; rep < 41; ++rep)
        for (size_t k = 0; k < kernels.size(); ++k) {
            const auto t0 = clock::now();
            for (int i = 0; i < calls[k]; ++i) kernels[k]->run_soa(in.data(), out.data(), nullptr, timed_lanes);
            const double ns = std::chrono::duration<double, std::nano>(clock::now() - t0).count();
            best[k] = std::min(best[k], ns / (double(calls[k]) * timed_lanes));
        }
    return best;
}

std::vector<std::vector<float>> draw(const std::function<void(Random&, float*)>& sample, int words, size_t n,
                                     uint64_t seed) {
    Random g(seed);
    std::vector<std::vector<float>> in(words, std::vector<float>(n));
    std::vector<float> lane(words);
    for (size_t i = 0; i < n; ++i) {
        sample(g, lane.data());
        for (int k = 0; k < words; ++k) in[k][i] = lane[k];
    }
    return in;
}

std::vector<const float*> pointers(const std::vector<std::vector<float>>& v) {
    std::vector<const float*> p;
    for (const auto& w : v) p.push_back(w.data());
    return p;
}

std::vector<float*> pointers(std::vector<std::vector<float>>& v) {
    std::vector<float*> p;
    for (auto& w : v) p.push_back(w.data());
    return p;
}

void run_row(const Row& row, uint64_t seed) {
    const int words = row.in_words;
    const std::vector<std::vector<float>> in = draw(row.sample, words, samples, seed);
    const ir::Interpreter interp(row.program);
    const int comps = interp.output_components();
    std::vector<double> ref(samples * comps);
    std::vector<uint32_t> packet(words);
    for (size_t i = 0; i < samples; ++i) {
        for (int k = 0; k < words; ++k) packet[k] = std::bit_cast<uint32_t>(in[k][i]);
        interp.run(packet.data(), nullptr, &ref[i * comps]);
    }

    Measured m[2];
    std::shared_ptr<const jit::Kernel> kernels[2];
    std::vector<std::vector<float>> out(comps, std::vector<float>(samples));
    std::vector<float> lane(words);
    const std::vector<int> ws = widths();
    for (int t = 0; t < 2; ++t)
        for (size_t w = 0; w < ws.size(); ++w) {
            const auto kernel = compile(row.program, t ? ir::Tier::Fast : ir::Tier::Accurate, ws[w]);
            if (ws[w] == jit::host_width()) kernels[t] = kernel;
            kernel->run_soa(pointers(in).data(), pointers(out).data(), nullptr, samples);
            for (size_t i = 0; i < samples; ++i) {
                for (int k = 0; k < words; ++k) lane[k] = in[k][i];
                for (int c = 0; c < comps; ++c) {
                    const double r = ref[i * comps + c];
                    const double err = abs_error(out[c][i], r);
                    m[t].max_abs = std::max(m[t].max_abs, err);
                    m[t].max_ulp[w] = std::max(m[t].max_ulp[w], err / ulp_of(static_cast<float>(r)));
                    const double allowed = row.bound[t].allowed(lane.data(), r);
                    if (err > 0) m[t].of_bound = std::max(m[t].of_bound, allowed > 0 ? err / allowed : INFINITY);
                }
            }
        }
    const std::vector<std::vector<float>> timed =
        draw(row.timing ? row.timing : row.sample, words, timed_lanes, seed + 1000);
    const std::vector<double> ns = ns_per_element({kernels[0].get(), kernels[1].get()}, pointers(timed), pointers(out));
    for (int t = 0; t < 2; ++t) {
        std::printf("%-10s %-31s %-9s %-34s", t ? "" : row.op, t ? "" : row.domain, t ? "fast" : "accurate",
                    row.bound[t].text);
        for (size_t w = 0; w < ws.size(); ++w) std::printf(" %9.4g", m[t].max_ulp[w]);
        std::printf(" %10.3g %8.3f %8.3f", m[t].max_abs, m[t].of_bound, ns[t]);
        if (t) std::printf("  %6.2fx", ns[0] / ns[1]);
        std::printf("%s\n", m[t].of_bound > 1 ? "  OUT OF BOUND" : "");
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::string only;
    for (int i = 1; i < argc; ++i) {
        if (std::string(argv[i]) == "--samples" && i + 1 < argc) {
            samples = std::stoull(argv[++i]);
        } else if (std::string(argv[i]) == "--op" && i + 1 < argc) {
            only = argv[++i];
        } else {
            std::fprintf(stderr,
                         "usage: %s [--samples N] [--op NAME]  (N samples per domain, default 2^20; "
                         "only the rows of op NAME)\n",
                         argv[0]);
            return 2;
        }
    }
    const int width = jit::host_width();
    std::printf("smash math_accuracy: host CPU %s, SIMD width %d (kernels keep denormals: no flush-to-zero)\n",
                jit::host_cpu().c_str(), width);
    std::printf("errors vs the double-precision interpreter over %zu samples per domain at each width; "
                "time: one-op kernels over %zu lanes at width %d\n",
                samples, timed_lanes, width);
    std::printf("max ulp: |got - ref| / ulp(float(ref)) per width (2^-149 for results near 0, so absolute-bounded "
                "ops show large values);\nmax abs, of bound: over all widths; of bound: worst error / allowed error "
                "(<= 1 meets docs/precision.md); speedup: accurate ns / fast ns\n\n");
    std::printf("%-10s %-31s %-9s %-34s", "op", "domain", "tier", "bound");
    for (int w : widths()) std::printf(" %9s", ("ulp w" + std::to_string(w)).c_str());
    std::printf(" %10s %8s %8s  %7s\n", "max abs", "of bound", "ns/elem", "speedup");
    const std::vector<Row> all = rows();
    for (size_t i = 0; i < all.size(); ++i)  // each row's seed is its place in the table, whatever --op picks
        if (only.empty() || only == all[i].op) run_row(all[i], i + 1);

    // The cost of a kernel that only moves data, for scale.
    std::vector<float> x(timed_lanes, 1.0f), y(timed_lanes);
    const auto k = compile(program(Op::Neg), ir::Tier::Accurate);
    std::printf("\ntimed on operands and results in the normal range; loop and memory overhead (a one-op neg kernel): "
                "%.3f ns/elem\n",
                ns_per_element({k.get()}, {x.data()}, {y.data()})[0]);
    return 0;
}
