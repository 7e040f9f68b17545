// The fuzzer's oracle bounds, op by op: beside each double-precision reference value (bit for bit
// the interpreter's), how far a correct float kernel's value may lie from it, from docs/precision.md's
// per-op bounds. fuzz_shadow.hpp propagates them through a program. Header-only, no gtest.
//
// Why bounds and not a fixed tolerance: the interpreter keeps every intermediate in double, the
// kernel rounds every op to float, so errors compound (cancellation in a - b, exp of an inexact
// argument, a loop that multiplies). No single ULP tolerance is both sound and tight. Instead each
// component carries an Approx:
//   Num      the kernel's value f is finite and |f - r| <= e (r the interpreter's double);
//   Special  r is +-inf or NaN and the kernel must give the same infinity or a NaN;
//   Unknown  nothing is promised (an op's argument range admits NaN, overflow, a pole ...).
// Each rule is a worst case over the operand intervals [r - e, r + e] (a mean-value or interval
// bound, not first order), plus the op's rounding from docs/precision.md for the program's tier, plus
// 2^-50 |r| for the interpreter's own double rounding; values that could reach 2^127 go Unknown
// because float overflows where double does not. Bools are certain (Num, e = 0) or Unknown: a
// comparison is certain when its operands' intervals are separated or both are exact.
// Control decisions (if, break, continue) on an uncertain bool taint the lane: the kernel may have
// taken the other path, so that lane is not judged. The generator makes such decisions rare by
// comparing integer-valued counters and inputs against constants far apart, so almost every lane
// is judged, and a divergence on a certain decision is a real bug, never rounding.
//
// Assumption: kernels evaluate each op as written (no reassociation across ops): math.cpp sets no
// fast-math flags in either tier (docs/precision.md); if that changes, the fast tier's add/mul
// rules must become order-independent (u * sum of |terms| per chain).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "smash/ir/interpreter.hpp"
#include "smash/ir/program.hpp"
#include "smash/ir/texture.hpp"

namespace smash::fuzz {

using ir::Op;

inline constexpr double float_ulp = 0x1p-23;       // ulp(x) <= 2^-23 |x| for normal x
inline constexpr double min_ulp = 0x1p-149;        // ulp below 2^-126
inline constexpr double overflow_guard = 0x1p127;  // a float computation near here may overflow
inline constexpr double nan_d = std::numeric_limits<double>::quiet_NaN();
inline constexpr double inf_d = std::numeric_limits<double>::infinity();
// Largest |d noise / d x_i| of Perlin's 3D noise and of the 4D extension, measured 3.14 and 2.35
// by finite differences over 2e6 points; with margin.
inline constexpr double noise3_lipschitz = 5, noise4_lipschitz = 4;

struct Approx {
    enum State : uint8_t { Num, Special, Unknown };
    State state = Unknown;
    bool exact = false;   // the kernel's value is bit for bit float(r), and r is a float
    bool nonneg = false;  // Num: the kernel's value is >= 0 (or -0)
    double r = 0;         // the interpreter's value (set in every state)
    double e = 0;         // Num: |kernel - r| <= e

    bool num() const { return state == Num; }
    bool unknown() const { return state == Unknown; }
    bool is_nan() const { return state == Special && std::isnan(r); }
    // Exactly known to both sides: exact numbers and specials (NaN-ness and infinities agree).
    bool pinned() const { return state == Special || exact; }
    double lo() const { return r - e; }
    double hi() const { return r + e; }
    double mag() const { return std::fabs(r) + e; }
};

inline Approx unknown(double r) {
    Approx a;
    a.r = r;
    return a;
}

inline Approx special(double r) {
    Approx a;
    a.state = Approx::Special;
    a.r = r;
    return a;
}

// A float both sides hold exactly (an input, a constant, an exact op's result).
inline Approx exact(double r) {
    if (!std::isfinite(r)) return special(r);
    Approx a;
    a.state = Approx::Num;
    a.exact = true;
    a.nonneg = !(r < 0);
    a.r = r;
    return a;
}

// A computed value: r within e (rounding included), widened for this analysis' own rounding.
inline Approx bounded(double r, double e, bool nonneg = false) {
    if (!std::isfinite(r) || !(e < inf_d)) return unknown(r);
    const double w = e * (1 + 0x1p-20) + std::fabs(r) * 0x1p-50;
    if (std::fabs(r) + w >= overflow_guard) return unknown(r);
    Approx a;
    a.state = Approx::Num;
    a.r = r;
    a.e = w;
    a.nonneg = nonneg || r - w >= 0;
    return a;
}

// n ULP at magnitude `mag`, denormals included.
inline double ulps(double n, double mag) { return n * (float_ulp * mag + min_ulp); }

inline bool fast_tier(ir::Tier t) { return t == ir::Tier::Fast; }

// Fast pow is exp2(y * log2 x) on |x|: log2's error (3 ULP, or 2^-21 absolute near 1) scaled by
// |y|, the product's rounding, then exp2's 3 + 2|t| ULP and its sensitivity to t.
inline double fast_pow_error(double mag, double log2x_max, double y_max) {
    const double t_max = y_max * log2x_max;
    const double dt = y_max * (3 * float_ulp * log2x_max + 0x1p-21) + 0x1p-24 * t_max;
    return mag * (std::expm1(std::log(2.0) * dt * 1.01) + (3 + 2 * t_max) * float_ulp) + 4 * min_ulp;
}

// The rounding term of a unary op whose operand lies in [lo, hi] and result within `mag`.
inline double unary_rounding(Op op, ir::Tier tier, double lo, double hi, double mag) {
    const bool fast = fast_tier(tier);
    const double x_max = std::max(std::fabs(lo), std::fabs(hi));
    switch (op) {
    case Op::Neg:
    case Op::Abs:
    case Op::Floor: return 0;
    case Op::Frac: return 2 * 0x1p-24;  // x - floor(x) rounds (tiny negative x), then the clamp below 1
    case Op::Sqrt: return ulps(fast ? 3 : 0.5, mag);
    case Op::Rsqrt: return ulps(fast ? 2 : 1.5, mag);
    case Op::Exp:
    case Op::Exp2: return ulps(fast ? 3 + 2 * x_max : 1, mag);
    case Op::Log:
    case Op::Log2:
        if (!fast) return ulps(1, mag);
        return ulps(3, mag) + (hi >= 0.5 && lo <= 2 ? 0x1p-21 : 0);
    case Op::Sin:
    case Op::Cos:
        if (!fast) return ulps(1, mag);
        return x_max <= 3.14159265 ? 0x1p-11 : x_max * 0x1p-12;
    default: return inf_d;
    }
}

inline Approx unary(Op op, const Approx& a, ir::Tier tier) {
    const double r = ir::eval_scalar(op, a.r);
    const bool fast = fast_tier(tier);
    if (a.unknown()) return unknown(r);
    const bool nonneg_result = op == Op::Abs || op == Op::Sqrt || op == Op::Rsqrt || op == Op::Exp || op == Op::Exp2 ||
                               op == Op::Frac || (op == Op::Floor && a.nonneg);
    if (a.pinned()) {
        if (!std::isfinite(r)) return special(r);
        if (op == Op::Neg || op == Op::Abs || op == Op::Floor) return exact(r);
        if (op == Op::Sqrt && !fast && static_cast<float>(r) == r) return exact(r);
        return bounded(r, unary_rounding(op, tier, a.r, a.r, std::fabs(r)), nonneg_result);
    }
    const double lo = a.lo(), hi = a.hi();
    // A little extra width where a rule looks at interval ends (floor's cells).
    const double w = a.e * (1 + 0x1p-20) + std::fabs(a.r) * 0x1p-50;
    switch (op) {
    case Op::Neg: return bounded(r, a.e);
    case Op::Abs: return bounded(r, a.e, true);
    case Op::Floor: return bounded(r, std::floor(a.r + w) - std::floor(a.r - w), a.nonneg);
    case Op::Frac:
        if (std::floor(a.r - w) == std::floor(a.r + w))
            return bounded(r, a.e + unary_rounding(op, tier, lo, hi, 1), true);
        return bounded(r, 1, true);  // both in [0, 1)
    case Op::Sqrt: {
        if (!(a.nonneg || lo >= 0) || a.r < 0) return unknown(r);
        const double l = std::max(lo, 0.0);
        const double s = std::max(std::sqrt(a.r) - std::sqrt(l), std::sqrt(hi) - std::sqrt(a.r));
        return bounded(r, s + unary_rounding(op, tier, l, hi, std::sqrt(hi)), true);
    }
    case Op::Rsqrt: {
        if (!(lo > 0)) return unknown(r);
        const double s = 1 / std::sqrt(lo) - 1 / std::sqrt(a.r);
        return bounded(r, s + unary_rounding(op, tier, lo, hi, 1 / std::sqrt(lo)), true);
    }
    case Op::Exp:
    case Op::Exp2: {
        const double k = op == Op::Exp ? 1.0 : std::log(2.0);
        const double s = r * std::expm1(k * a.e);
        return bounded(r, s + unary_rounding(op, tier, lo, hi, r + s), true);
    }
    case Op::Log:
    case Op::Log2: {
        if (!(lo > 0)) return unknown(r);
        const double k = op == Op::Log ? 1.0 : 1 / std::log(2.0);
        const double s = -std::log1p(-a.e / a.r) * k;
        const double mag = std::max(std::fabs(std::log(lo)), std::fabs(std::log(hi))) * k;
        return bounded(r, s + unary_rounding(op, tier, lo, hi, mag));
    }
    case Op::Sin:
    case Op::Cos: {
        const double s = std::min(a.e, 2.0);
        const double e = s + unary_rounding(op, tier, lo, hi, std::min(std::fabs(r) + s, 1.0));
        return bounded(r, std::min(e, 2.0));  // both sides are in [-1, 1]
    }
    default: break;
    }
    (void)fast;
    return unknown(r);
}

// min/max: exact ops; a NaN operand loses, an infinity wins or loses outright.
inline Approx min_max(Op op, const Approx& a, const Approx& b, double r) {
    if (a.unknown() || b.unknown()) return unknown(r);
    if (a.is_nan()) return b;
    if (b.is_nan()) return a;
    if (a.state == Approx::Special || b.state == Approx::Special) {
        if (a.state == Approx::Special && b.state == Approx::Special) return special(r);
        const Approx& s = a.state == Approx::Special ? a : b;
        const Approx& x = a.state == Approx::Special ? b : a;
        const bool s_wins = op == Op::Min ? s.r < 0 : s.r > 0;
        return s_wins ? s : x;
    }
    Approx out;
    out.state = Approx::Num;
    out.r = r;
    out.exact = a.exact && b.exact;
    out.e = out.exact ? 0 : std::max(a.e, b.e);
    out.nonneg = op == Op::Min ? a.nonneg && b.nonneg : a.nonneg || b.nonneg;
    return out;
}

inline double mul_sensitivity(const Approx& a, const Approx& b) {
    return std::fabs(a.r) * b.e + std::fabs(b.r) * a.e + a.e * b.e;
}

// pow on operand intervals, both Num and not both exact.
inline Approx pow_bound(const Approx& x, const Approx& y, double r, ir::Tier tier) {
    const bool fast = fast_tier(tier);
    if (y.exact && y.r == std::floor(y.r) && std::fabs(y.r) <= 64) {
        const double n = y.r;
        if (n == 0) return exact(1.0);  // pow(x, 0) = 1 for every x
        double s;
        if (n > 0) {
            s = n * std::pow(x.mag(), n - 1) * x.e;
        } else {
            const double l = std::fabs(x.r) - x.e;  // |x| >= l > 0 on the interval
            if (!(l > 0)) return unknown(r);
            s = -n * std::pow(l, n - 1) * x.e;
        }
        const double mag = std::fabs(r) + s;
        const double l2 =
            std::max(std::fabs(std::log2(std::max(std::fabs(x.r) - x.e, 0x1p-149))), std::fabs(std::log2(x.mag())));
        const double rnd = fast ? fast_pow_error(mag, l2, std::fabs(n)) : ulps(1, mag);
        return bounded(r, s + rnd, x.nonneg || std::fmod(n, 2) == 0);
    }
    if (!(x.lo() > 0)) return unknown(r);
    const double ln_lo = std::log(x.lo()), ln_hi = std::log(x.hi());
    const double z[4] = {y.lo() * ln_lo, y.lo() * ln_hi, y.hi() * ln_lo, y.hi() * ln_hi};
    const double z_lo = *std::min_element(z, z + 4), z_hi = *std::max_element(z, z + 4);
    const double v_lo = std::exp(z_lo), v_hi = std::exp(z_hi);
    const double s = std::max(v_hi - r, r - v_lo);
    const double l2 = std::max(std::fabs(ln_lo), std::fabs(ln_hi)) / std::log(2.0);
    const double rnd = fast ? fast_pow_error(v_hi, l2, y.mag()) : ulps(1, v_hi);
    return bounded(r, s + rnd, true);
}

inline Approx binary(Op op, const Approx& a, const Approx& b, ir::Tier tier, bool same_operand = false) {
    const double r = ir::eval_scalar(op, a.r, b.r);
    const bool fast = fast_tier(tier);
    if (op == Op::Min || op == Op::Max) return min_max(op, a, b, r);
    if (a.unknown() || b.unknown()) return unknown(r);
    if (a.pinned() && b.pinned()) {
        if (!std::isfinite(r)) return special(r);
        const bool correctly_rounded = op == Op::Add || op == Op::Sub || op == Op::Mul || (op == Op::Div && !fast);
        if (correctly_rounded && a.exact && b.exact && static_cast<float>(r) == r) return exact(r);
        const double mag = std::fabs(r);
        switch (op) {
        case Op::Add:
        case Op::Sub:
        case Op::Mul: return bounded(r, ulps(0.5, mag));
        case Op::Div:
            if (fast && b.exact && !(std::fabs(b.r) >= 0x1p-126 && std::fabs(b.r) <= 0x1p126)) return unknown(r);
            return bounded(r, ulps(fast ? 2.5 : 0.5, mag));
        case Op::Pow: {
            if (!fast) return bounded(r, ulps(1, mag));
            if (!a.exact || !b.exact || a.r == 0) return bounded(r, 0);  // special operands: exact specials
            return bounded(r, fast_pow_error(mag, std::fabs(std::log2(std::fabs(a.r))), std::fabs(b.r)));
        }
        default: return unknown(r);
        }
    }
    if (a.state == Approx::Special || b.state == Approx::Special) {
        if (op == Op::Pow) return unknown(r);
        if (a.is_nan() || b.is_nan()) return special(nan_d);
        // An infinity against an interval: the op at its ends, its middle and 0 if inside.
        const bool a_special = a.state == Approx::Special;
        const Approx& s = a_special ? a : b;
        const Approx& x = a_special ? b : a;
        double pts[4] = {x.lo(), x.hi(), x.r, 0.0};
        const int np = x.lo() <= 0 && x.hi() >= 0 ? 4 : 3;
        double v[4];
        for (int k = 0; k < np; ++k)
            v[k] = a_special ? ir::eval_scalar(op, s.r, pts[k]) : ir::eval_scalar(op, pts[k], s.r);
        bool all_nan = true, all_same_inf = true, all_finite = true;
        double dev = 0;
        for (int k = 0; k < np; ++k) {
            all_nan = all_nan && std::isnan(v[k]);
            all_same_inf = all_same_inf && std::isinf(v[k]) && v[k] == v[0];
            all_finite = all_finite && std::isfinite(v[k]);
            if (std::isfinite(v[k])) dev = std::max(dev, std::fabs(v[k] - r));
        }
        if (all_nan) return special(nan_d);
        if (all_same_inf) return special(v[0]);
        if (all_finite) return bounded(r, dev + ulps(0.5, std::fabs(r)));
        return unknown(r);
    }
    // Both Num.
    switch (op) {
    case Op::Add:
    case Op::Sub: {
        const double s = a.e + b.e;
        return bounded(r, s + ulps(0.5, std::fabs(r) + s), op == Op::Add && a.nonneg && b.nonneg);
    }
    case Op::Mul: {
        const double s = mul_sensitivity(a, b);
        return bounded(r, s + ulps(0.5, std::fabs(r) + s), same_operand || (a.nonneg && b.nonneg));
    }
    case Op::Div: {
        const double l = std::fabs(b.r) - b.e;  // |divisor| >= l on its interval
        if (!(l > 0)) return unknown(r);
        if (fast && !(l >= 0x1p-126 && b.mag() <= 0x1p126)) return unknown(r);
        const double s = (std::fabs(a.r) * b.e + std::fabs(b.r) * a.e) / (std::fabs(b.r) * l);
        return bounded(r, s + ulps(fast ? 2.5 : 0.5, std::fabs(r) + s), a.nonneg && b.nonneg);
    }
    case Op::Pow: return pow_bound(a, b, r, tier);
    default: return unknown(r);
    }
}

inline Approx clamp(const Approx& x, const Approx& lo, const Approx& hi, ir::Tier tier) {
    const double r = ir::eval_scalar(Op::Clamp, x.r, lo.r, hi.r);
    (void)tier;
    const Approx t = min_max(Op::Max, x, lo, ir::eval_scalar(Op::Max, x.r, lo.r));
    Approx out = min_max(Op::Min, t, hi, r);
    // Whatever x is (NaN, infinity, unknown), the result lies in [min(lo, hi), hi].
    if (lo.num() && hi.num()) {
        const double bottom = std::min(lo.lo(), hi.lo());
        const double range = hi.hi() - bottom;
        if (out.unknown()) return bounded(r, range, bottom >= 0);
        if (out.num() && !out.exact && range < out.e) out.e = range;
    }
    return out;
}

// lerp(a, b, t) = a + t * (b - a), evaluated so by both sides.
inline Approx lerp(const Approx& a, const Approx& b, const Approx& t, ir::Tier tier) {
    Approx s = binary(Op::Add, a, binary(Op::Mul, t, binary(Op::Sub, b, a, tier), tier), tier);
    s.r = ir::eval_scalar(Op::Lerp, a.r, b.r, t.r);
    return s;
}

inline Approx compare(Op op, const Approx& a, const Approx& b) {
    const double r = ir::eval_scalar(op, a.r, b.r);
    if (a.unknown() || b.unknown()) return unknown(r);
    // Certain when both values are known exactly (e = 0: the kernel's equals r numerically, and
    // -0 == +0), a NaN or an infinity is involved, or the intervals are apart.
    const bool certain =
        (a.pinned() && b.pinned()) || (a.num() && b.num() && a.e == 0 && b.e == 0) || a.is_nan() || b.is_nan() ||
        a.state == Approx::Special || b.state == Approx::Special ||
        std::fabs(a.r - b.r) > (a.e + b.e) * (1 + 0x1p-20) + (std::fabs(a.r) + std::fabs(b.r)) * 0x1p-50;
    return certain ? exact(r) : unknown(r);
}

inline Approx logic(Op op, const Approx& a, const Approx& b) {
    const double r = ir::eval_scalar(op, a.r, b.r);
    const bool ca = !a.unknown(), cb = !b.unknown();
    if (op == Op::Not) return ca ? exact(r) : unknown(r);
    const double dominant = op == Op::And ? 0 : 1;  // false decides an and, true an or
    if ((ca && a.r == dominant) || (cb && b.r == dominant) || (ca && cb)) return exact(r);
    return unknown(r);
}

inline Approx select(const Approx& c, const Approx& a, const Approx& b, bool is_bool) {
    if (!c.unknown()) return c.r != 0 ? a : b;
    const double r = c.r != 0 ? a.r : b.r;
    if (is_bool) return !a.unknown() && !b.unknown() && a.r == b.r ? exact(r) : unknown(r);
    if (a.num() && b.num()) return bounded(r, std::max(a.e, b.e) + std::fabs(a.r - b.r), a.nonneg && b.nonneg);
    if (a.state == Approx::Special && b.state == Approx::Special && (std::isnan(a.r) ? std::isnan(b.r) : a.r == b.r))
        return special(r);
    return unknown(r);
}

using Tuple = std::array<Approx, 4>;

// Dot product: products and sums in order (gamma_n * sum |a_i b_i| accurate, twice that fast).
inline Approx dot(const Tuple& a, const Tuple& b, int n, ir::Tier tier, bool same_operand) {
    double r = 0;
    for (int i = 0; i < n; ++i) r += a[i].r * b[i].r;
    bool all_num = true, all_pinned = true, any_unknown = false, any_nan = false;
    double p = 0, s = 0;
    for (int i = 0; i < n; ++i) {
        all_num = all_num && a[i].num() && b[i].num();
        all_pinned = all_pinned && a[i].pinned() && b[i].pinned();
        any_unknown = any_unknown || a[i].unknown() || b[i].unknown();
        any_nan = any_nan || a[i].is_nan() || b[i].is_nan();
        const double pi = (std::fabs(a[i].r) + a[i].e) * (std::fabs(b[i].r) + b[i].e);
        if (std::isfinite(pi)) p += pi;
        if (a[i].num() && b[i].num()) s += mul_sensitivity(a[i], b[i]);
    }
    if (any_unknown) return unknown(r);
    if (p >= overflow_guard) return unknown(r);  // a product or partial sum may overflow in float
    const double gamma = n * 0x1p-24 / (1 - n * 0x1p-24);
    const double rnd = (fast_tier(tier) ? 2 : 1) * gamma * p + n * min_ulp;
    if (all_num) return bounded(r, s + rnd, same_operand);
    if (all_pinned) return std::isfinite(r) ? bounded(r, rnd) : special(r);
    return any_nan ? special(nan_d) : unknown(r);
}

inline Tuple cross(const Tuple& a, const Tuple& b, ir::Tier tier) {
    Tuple out;
    const int idx[3][2] = {{1, 2}, {2, 0}, {0, 1}};
    for (int c = 0; c < 3; ++c) {
        const int j = idx[c][0], k = idx[c][1];
        const Approx* ops[4] = {&a[j], &b[k], &a[k], &b[j]};
        const double r = a[j].r * b[k].r - a[k].r * b[j].r;
        bool any_unknown = false, all_num = true, all_pinned = true, any_nan = false;
        for (const Approx* o : ops) {
            any_unknown = any_unknown || o->unknown();
            all_num = all_num && o->num();
            all_pinned = all_pinned && o->pinned();
            any_nan = any_nan || o->is_nan();
        }
        // Finite products only: an infinite operand's product is infinite on both sides, but a
        // finite one near 2^128 overflows only in float.
        const double p1 = a[j].mag() * b[k].mag(), p2 = a[k].mag() * b[j].mag();
        const double finite_p = (std::isfinite(p1) ? p1 : 0) + (std::isfinite(p2) ? p2 : 0);
        const double rnd = (fast_tier(tier) ? 2 : 1) * (0x1p-24 * finite_p * 2 + 3 * min_ulp);
        if (any_unknown) {
            out[c] = unknown(r);
        } else if (any_nan) {
            out[c] = special(nan_d);
        } else if (finite_p >= overflow_guard) {
            out[c] = unknown(r);
        } else if (all_num) {
            out[c] = bounded(r, mul_sensitivity(a[j], b[k]) + mul_sensitivity(a[k], b[j]) + rnd);
        } else if (all_pinned) {
            out[c] = std::isfinite(r) ? bounded(r, rnd) : special(r);
        } else {
            out[c] = unknown(r);
        }
    }
    return out;
}

inline Approx length(const Tuple& a, int n, ir::Tier tier) {
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += a[i].r * a[i].r;
    const double r = std::sqrt(sum);
    bool any_unknown = false, any_nan = false, any_inf = false;
    double e2 = 0;
    for (int i = 0; i < n; ++i) {
        any_unknown = any_unknown || a[i].unknown();
        any_nan = any_nan || a[i].is_nan();
        any_inf = any_inf || (a[i].state == Approx::Special && std::isinf(a[i].r));
        e2 += a[i].e * a[i].e;
    }
    if (any_unknown) return unknown(r);
    if (any_nan) return special(nan_d);
    if (any_inf) return special(inf_d);
    const double s = std::sqrt(e2);  // | |f| - |r| | <= |f - r|
    return bounded(r, s + ulps(fast_tier(tier) ? n / 2.0 + 1.5 : 1, r + s), true);
}

inline Tuple normalize(const Tuple& a, int n, ir::Tier tier) {
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += a[i].r * a[i].r;
    const double len = std::sqrt(sum);
    Tuple out;
    double r[4];
    for (int i = 0; i < n; ++i) r[i] = len == 0 ? 0.0 : a[i].r / len;
    bool any_unknown = false, any_special = false, all_exact = true;
    double e2 = 0;
    for (int i = 0; i < n; ++i) {
        any_unknown = any_unknown || a[i].unknown();
        any_special = any_special || a[i].state == Approx::Special;
        all_exact = all_exact && a[i].exact;
        e2 += a[i].e * a[i].e;
    }
    const double round_ulps = fast_tier(tier) ? 4 : 2.5;
    for (int i = 0; i < n; ++i) {
        if (any_unknown) {
            out[i] = unknown(r[i]);
        } else if (any_special) {
            // An infinite component: NaN there, 0 elsewhere; a NaN: NaN everywhere (both sides).
            out[i] = std::isfinite(r[i]) ? bounded(r[i], 0) : special(r[i]);
        } else if (all_exact) {
            out[i] = bounded(r[i], ulps(round_ulps, std::fabs(r[i])));
        } else {
            const double E = std::sqrt(e2);
            // |f/|f| - r/|r|| <= 2 |f - r| / |r|; where f may be 0 (E >= |r|) any unit vector or 0.
            const double s = len > E ? std::min(2 * E / len, 2.0) : 1 + std::fabs(r[i]) + 0x1p-20;
            out[i] = bounded(r[i], s + ulps(round_ulps, std::fabs(r[i]) + s));
        }
    }
    return out;
}

// Noise: Lipschitz in the coordinates, plus the tier's bound; the kernel maps non-finite
// coordinates to 0 and always returns a value in [-1, 1].
inline Approx noise(const Tuple& a, int n, ir::Tier tier) {
    double x[4] = {0, 0, 0, 0};
    for (int i = 0; i < n; ++i) x[i] = std::isfinite(a[i].r) ? a[i].r : 0.0;
    const double r = n == 4 ? ir::reference_noise4(x[0], x[1], x[2], x[3]) : ir::reference_noise(x[0], x[1], x[2]);
    bool all_known = true;
    double s = 0;
    for (int i = 0; i < n; ++i) {
        all_known = all_known && !a[i].unknown();
        s += a[i].num() ? a[i].e : 0;
    }
    if (!std::isfinite(r)) return unknown(r);
    if (!all_known) return bounded(r, 1 + std::fabs(r));
    const double e = s * (n == 4 ? noise4_lipschitz : noise3_lipschitz) + (fast_tier(tier) ? 0x1p-11 : 0x1p-20);
    return bounded(r, std::min(e, 1 + std::fabs(r)));
}

// The noise gradient (Op::NoiseGrad, from analytic derivatives): the gradient of the wrapped
// point, Lipschitz in the coordinates with the noise's second derivatives (|d2 noise| < 40, a
// generous bound on the measured ~25), plus its float evaluation (2e-5 in both tiers); 0 for a
// component noise reads as 0.
inline Tuple noise_gradient(const Tuple& a, int n) {
    double x[4] = {0, 0, 0, 0}, g[4] = {0, 0, 0, 0};
    bool all_known = true;
    double s = 0;
    for (int i = 0; i < n; ++i) {
        x[i] = std::isfinite(a[i].r) ? a[i].r : 0.0;
        all_known = all_known && !a[i].unknown();
        s += a[i].num() ? a[i].e : 0;
    }
    ir::reference_noise_gradient(x, n, g);
    Tuple r{};
    for (int i = 0; i < n; ++i) {
        if (!std::isfinite(a[i].r)) g[i] = 0;
        r[i] = all_known ? bounded(g[i], 40 * s + 2e-5) : unknown(g[i]);
    }
    return r;
}

}  // namespace smash::fuzz
