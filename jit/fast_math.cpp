// The fast tier's own transcendental functions and rsqrt: range reductions and minimax polynomials
// inlined as FMAs, each with its error bound.
#include "math.hpp"

#include <limits>
#include <vector>

#include <llvm/IR/Intrinsics.h>
#include <llvm/IR/IntrinsicsX86.h>

namespace smash::jit {

using llvm::Value;

// ---- The fast tier's own functions. ----
//
// Each one is a range reduction that is exact (or nearly so) in float, a minimax polynomial fitted
// in 60-digit arithmetic and rounded to float coefficients (the "approximation" error quoted is
// that of the rounded coefficients, in exact arithmetic), and a reconstruction; the evaluation in
// float adds the rounding error quoted beside it. The "measured" figures are the worst errors against
// double-precision references over all floats of the op's domain (every 7th bit pattern).
// Special values come out of the arithmetic itself where the comments say so, and from explicit
// selects elsewhere; no fast-math flag is set, so NaN inputs stay NaN. At width 16 AVX-512's
// getexp/getmant/scalef (exact, with denormals and special values handled in hardware) replace the
// integer bit manipulation of the generic path, and rsqrt14 (relative error < 2^-14) seeds the
// Newton step of rsqrt and normalize. Both paths give the same results for exp, exp2, log, log2, pow.

Value* MathLowering::fma(Value* a, Value* b, Value* c) {
    return b_.CreateIntrinsic(llvm::Intrinsic::fma, {vf_}, {a, b, c});
}

// c[0] + x (c[1] + x (c[2] + ...)), one FMA per coefficient.
Value* MathLowering::horner(Value* x, std::initializer_list<float> c) {
    const float* k = std::data(c) + c.size() - 1;
    Value* r = splat(*k);
    while (k != std::data(c)) r = fma(r, x, splat(*--k));
    return r;
}

Value* MathLowering::ints(uint32_t v) { return llvm::ConstantInt::get(vi_, v); }

Value* MathLowering::as_ints(Value* a) { return b_.CreateBitCast(a, vi_); }

Value* MathLowering::as_floats(Value* a) { return b_.CreateBitCast(a, vf_); }

// The 512-bit AVX-512 intrinsics used here, unmasked (all-ones mask, current rounding mode).
Value* MathLowering::avx512(llvm::Intrinsic::ID id, std::initializer_list<Value*> args) {
    llvm::Function* f = llvm::Intrinsic::getDeclaration(&m_, id);
    std::vector<Value*> a(args);
    Value* x = a[0];
    Value* all = b_.getInt16(0xffff);
    Value* current = b_.getInt32(4);  // _MM_FROUND_CUR_DIRECTION
    switch (id) {
    case llvm::Intrinsic::x86_avx512_mask_scalef_ps_512: return b_.CreateCall(f, {x, a[1], x, all, current});
    case llvm::Intrinsic::x86_avx512_mask_getexp_ps_512: return b_.CreateCall(f, {x, x, all, current});
    case llvm::Intrinsic::x86_avx512_mask_getmant_ps_512: return b_.CreateCall(f, {x, a[1], x, all, current});
    default: return b_.CreateCall(f, {x, x, all});  // rsqrt14
    }
}

// min(max(x, lo), hi) that keeps NaN (a select on an ordered compare, which x86's max/min match).
Value* MathLowering::keep_in(Value* x, float lo, float hi) {
    x = b_.CreateSelect(b_.CreateFCmpOLT(x, splat(lo)), splat(lo), x);
    return b_.CreateSelect(b_.CreateFCmpOGT(x, splat(hi)), splat(hi), x);
}

// k = t rounded to the nearest integer (|t| < 2^22), and at widths without AVX-512 also k's bits as
// an int32: adding and subtracting 1.5 * 2^23 rounds, and leaves k in the low bits of the sum. This
// avoids fptosi, whose result LLVM leaves undefined (poison) for NaN.
void MathLowering::round_to_int(Value* t, Value** k, Value** k_bits) {
    if (avx512_) {
        *k = intrinsic(llvm::Intrinsic::roundeven, t);
        *k_bits = nullptr;
        return;
    }
    Value* shifted = b_.CreateFAdd(t, splat(0x1.8p23f));
    *k = b_.CreateFSub(shifted, splat(0x1.8p23f));
    *k_bits = b_.CreateSub(as_ints(shifted), ints(0x4b400000));
}

// p * 2^k for integer k in [-252, 254], rounded once, denormal results included: scalef at width
// 16, else two multiplications by normal powers of two 2^(k >> 1) and 2^(k - (k >> 1)), the first
// exact.
Value* MathLowering::scale_by_pow2(Value* p, Value* k, Value* k_bits) {
    if (avx512_) return avx512(llvm::Intrinsic::x86_avx512_mask_scalef_ps_512, {p, k});
    Value* half = b_.CreateAShr(k_bits, ints(1));
    auto pow2 = [&](Value* e) { return as_floats(b_.CreateShl(b_.CreateAdd(e, ints(127)), ints(23))); };
    return b_.CreateFMul(b_.CreateFMul(p, pow2(half)), pow2(b_.CreateSub(k_bits, half)));
}

// exp2: x = k + f with k = round(x) and |f| <= 1/2 exact; 2^f = 1 + f Q(f), Q of degree 5:
// approximation error < 2^-26.7 relative, evaluation < 0.6 ULP. Measured: 0.86 ULP for normal
// results, 0.90 ULP of the denormal spacing below 2^-126; exp2 of an integer is exact. Clamping x
// to [-151, 129] keeps k in scale_by_pow2's range without changing the result (2^-151 rounds to 0,
// 2^128 overflows to inf); NaN passes through.
Value* MathLowering::fast_exp2(Value* x) {
    x = keep_in(x, -151.0f, 129.0f);
    Value *k, *k_bits;
    round_to_int(x, &k, &k_bits);
    Value* f = b_.CreateFSub(x, k);
    Value* q =
        horner(f, {0x1.62e430p-1f, 0x1.ebfbe0p-3f, 0x1.c6af6cp-5f, 0x1.3b2a54p-7f, 0x1.5f0890p-10f, 0x1.44138ap-13f});
    return scale_by_pow2(fma(f, q, splat(1.0f)), k, k_bits);
}

// exp: k = round(x log2 e), r = x - k ln 2 in two FMA steps (Cody-Waite). x - k ln2_hi is exact:
// for k != 0 both are multiples of 2^-25 (ln2_hi = float(ln 2) ends in zero bits) and |r| < 0.35 fits
// in 24 bits at that spacing; the ln2_lo step rounds once, relative to r. e^r = 1 + r Q(r), Q of degree 5:
// approximation error < 2^-26.5 relative, evaluation < 0.6 ULP. Measured: 0.98 ULP (0.84 ULP of the denormal spacing
// for results below 2^-126) over 2^25 random arguments and every 7th float. x is clamped to
// [-104, 89], where e^x is 0 and inf in float.
Value* MathLowering::fast_exp(Value* x) {
    x = keep_in(x, -104.0f, 89.0f);
    Value *k, *k_bits;
    round_to_int(b_.CreateFMul(x, splat(0x1.715476p+0f)), &k, &k_bits);
    Value* r = fma(k, splat(-0x1.62e430p-1f), x);
    r = fma(k, splat(0x1.05c610p-29f), r);  // -(ln 2 - ln2_hi)
    Value* q =
        horner(r, {0x1.000000p+0f, 0x1.000000p-1f, 0x1.55547cp-3f, 0x1.5554eap-5f, 0x1.123d82p-7f, 0x1.6d4316p-10f});
    return scale_by_pow2(fma(r, q, splat(1.0f)), k, k_bits);
}

// x = 2^e m with m in [sqrt(1/2), sqrt(2)), and p = ln(m) = ln(1 + f), f = m - 1 exact. p = f + f^2 P(f)
// with P of degree 7 fitted to (ln(1 + f) - f) / f^2: approximation error < 2^-24 relative to ln(m);
// the leading f is exact, so the evaluation adds < 2^-26 relative. At width 16 getexp/getmant give
// e and m, denormals included; e = -inf for +-0 and +inf for inf, m = NaN for x < 0 (-0 gives m = -1,
// harmless next to e = -inf). Elsewhere denormals are scaled by 2^23 first and log_specials
// supplies the special values.
void MathLowering::log_parts(Value* x, Value** e, Value** p) {
    Value* m;
    if (avx512_) {
        m = avx512(llvm::Intrinsic::x86_avx512_mask_getmant_ps_512, {x, b_.getInt32(8)});  // [1, 2), NaN if < 0
        *e = avx512(llvm::Intrinsic::x86_avx512_mask_getexp_ps_512, {x});
        Value* big = b_.CreateFCmpOGT(m, splat(0x1.6a09e6p+0f));
        m = b_.CreateSelect(big, b_.CreateFMul(m, splat(0.5f)), m);
        *e = b_.CreateSelect(big, b_.CreateFAdd(*e, splat(1.0f)), *e);
    } else {
        Value* tiny = b_.CreateFCmpOLT(x, splat(0x1p-126f));
        Value* scaled = b_.CreateSelect(tiny, b_.CreateFMul(x, splat(0x1p23f)), x);
        Value* t = b_.CreateSub(as_ints(scaled), ints(0x3f3504f3));  // bits of sqrt(1/2)
        *e = b_.CreateSIToFP(b_.CreateAShr(t, ints(23)), vf_);
        *e = b_.CreateSelect(tiny, b_.CreateFSub(*e, splat(23.0f)), *e);
        m = as_floats(b_.CreateAdd(b_.CreateAnd(t, ints(0x7fffff)), ints(0x3f3504f3)));
    }
    Value* f = b_.CreateFSub(m, splat(1.0f));
    Value* poly = horner(f, {-0x1.fffffep-2f, 0x1.555638p-2f, -0x1.000302p-2f, 0x1.990710p-3f, -0x1.53bb74p-3f,
                             0x1.2fd102p-3f, -0x1.21fd54p-3f, 0x1.67ed28p-4f});
    *p = fma(f, b_.CreateFMul(f, poly), f);
}

// log(+-0) = -inf, log(inf) = inf, log(x < 0 or NaN) = NaN, where log_parts' integer path does not
// produce them itself.
Value* MathLowering::log_specials(Value* x, Value* r) {
    if (avx512_) return r;
    const float inf = std::numeric_limits<float>::infinity();
    r = b_.CreateSelect(b_.CreateFCmpOEQ(x, splat(0.0f)), splat(-inf), r);
    r = b_.CreateSelect(b_.CreateFCmpOEQ(x, splat(inf)), splat(inf), r);
    return b_.CreateSelect(b_.CreateFCmpULT(x, splat(0.0f)), splat(std::numeric_limits<float>::quiet_NaN()), r);
}

// log = e ln2_hi + (e ln2_lo + p), both FMAs exact in the product. ln2_hi is ln 2 rounded down, so
// that both parts are positive and e = +-inf gives +-inf rather than inf - inf. Error: p's (< 2^-24
// relative, |p| <= 0.35) and one rounding. Measured: 1.06 ULP outside [0.5, 2] (denormals included),
// 4.6e-8 = 2^-24.4 absolute inside (the bound there is 2^-21).
Value* MathLowering::fast_log(Value* x) {
    Value *e, *p;
    log_parts(x, &e, &p);
    Value* r = fma(e, splat(0x1.62e42ep-1f), fma(e, splat(0x1.efa39ep-25f), p));
    return log_specials(x, r);
}

// log2 = e + p log2(e) in one FMA (the constant's 2^-26 relative error is below p's). Measured:
// 0.95 ULP outside [0.5, 2], 8.7e-8 = 2^-23.5 absolute inside; log2 of a power of two is exact.
Value* MathLowering::fast_log2(Value* x) {
    Value *e, *p;
    log_parts(x, &e, &p);
    return log_specials(x, fma(p, splat(0x1.715476p+0f), e));
}

// pow = exp2(y log2|x|) with the fast log2 and exp2, then C99's special values:
// - t = y log2|x| carries log2's relative error (< 2^-23 with its rounding) and the product's (2^-24),
//   which exp2 turns into a relative error of ln 2 |dt|: about 1.5 |t| ULP on top of exp2's 1 ULP
//   (docs/precision.md: "as exp2(y log2 x)"). Measured over 50M random (x, y) with |t| < 128:
//   <= 1.85 (1 + |t|) ULP, e.g. 6 ULP for |t| < 4, 213 ULP (1.3e-5 relative) for |t| near 128.
// - |x| = 0 and inf give log2 = -inf and inf, so 0^y and inf^y fall out of exp2(+-inf) = inf and 0;
//   so do |x| < 1 or > 1 with y = +-inf. |x| = 1 forces t = 0 (1^y = 1 for any y, (-1)^+-inf = 1;
//   (-1)^NaN is made NaN below as a non-integer exponent).
// - A negative x (sign bit set, so -0 and -inf too) takes the sign for odd integer y; a finite x < 0
//   with a non-integer y (NaN included) gives NaN; y = 0 gives 1, even for NaN x.
Value* MathLowering::fast_pow(Value* x, Value* y) {
    const float inf = std::numeric_limits<float>::infinity();
    Value* a = intrinsic(llvm::Intrinsic::fabs, x);
    Value *e, *p;
    log_parts(a, &e, &p);
    Value* l = log_specials(a, fma(p, splat(0x1.715476p+0f), e));
    Value* t = b_.CreateFMul(y, l);
    t = b_.CreateSelect(b_.CreateFCmpOEQ(a, splat(1.0f)), splat(0.0f), t);
    Value* r = fast_exp2(t);

    Value* is_int = b_.CreateFCmpOEQ(intrinsic(llvm::Intrinsic::roundeven, y), y);
    Value* half = b_.CreateFMul(y, splat(0.5f));
    Value* odd = b_.CreateAnd(is_int, b_.CreateFCmpUNE(intrinsic(llvm::Intrinsic::roundeven, half), half));
    Value* negative = b_.CreateICmpSLT(as_ints(x), ints(0));
    r = b_.CreateSelect(b_.CreateAnd(negative, odd), b_.CreateFNeg(r), r);
    Value* finite_negative = b_.CreateAnd(b_.CreateFCmpOLT(x, splat(0.0f)), b_.CreateFCmpOGT(x, splat(-inf)));
    r = b_.CreateSelect(b_.CreateAnd(finite_negative, b_.CreateNot(is_int)),
                        splat(std::numeric_limits<float>::quiet_NaN()), r);
    return b_.CreateSelect(b_.CreateFCmpOEQ(y, splat(0.0f)), splat(1.0f), r);
}

// sin, cos, tan: q = round(x 2/pi), r = x - q pi/2 in two FMA steps, t = x - q pio2_hi and
// r = t - q (pi/2 - pio2_hi). The first step is exact (x and q pio2_hi are multiples of 2^-24
// within 2 of each other, for |q| < 2^22), the second rounds once (2^-24 relative to r); the two
// constants leave 2^-49 |q| of q pi/2 out. q itself comes from the rounded product x 2/pi, so
// for large |x| it can be one off, and |r| reaches pi/4 + 2^-22 |x|: sin and cos take that into
// their bound (|x| 2^-12). With `exact_quadrant` (tan, whose error a large r would magnify) a lane
// whose |t| exceeds pi/4 moves to the next quadrant (t - pio2_hi is exact too) before the second
// step, so |r| <= pi/4 + 2^-49 |q|. Beyond |x| = 2^22 (where the shifter no longer rounds q) r is
// replaced by 0 x: no significant bits, and NaN for inf and NaN. `quadrant` holds q in its low
// bits.
void MathLowering::reduce_quadrant(Value* x, bool exact_quadrant, Value** r, Value** quadrant) {
    Value* shifted = b_.CreateFAdd(b_.CreateFMul(x, splat(0x1.45f306p-1f)), splat(0x1.8p23f));
    Value* q = b_.CreateFSub(shifted, splat(0x1.8p23f));
    *quadrant = as_ints(shifted);  // q in the low bits
    Value* t = fma(q, splat(-0x1.921fb6p+0f), x);
    if (exact_quadrant) {
        Value* up = b_.CreateFCmpOGT(t, splat(0x1.921fb6p-1f));
        Value* down = b_.CreateFCmpOLT(t, splat(-0x1.921fb6p-1f));
        Value* j = b_.CreateSelect(up, splat(1.0f), b_.CreateSelect(down, splat(-1.0f), splat(0.0f)));
        t = fma(j, splat(-0x1.921fb6p+0f), t);
        q = b_.CreateFAdd(q, j);
        *quadrant =
            b_.CreateAdd(*quadrant, b_.CreateSelect(up, ints(1), b_.CreateSelect(down, ints(0xffffffffu), ints(0))));
    }
    t = fma(q, splat(0x1.777a5cp-25f), t);  // -(pi/2 - pio2_hi)
    Value* in_range = b_.CreateFCmpOLT(intrinsic(llvm::Intrinsic::fabs, x), splat(0x1p22f));
    *r = b_.CreateSelect(in_range, t, b_.CreateFMul(x, splat(0.0f)));
}

// sin(r) = r + r^3 S(r^2) and cos(r) = 1 - r^2/2 + r^4 C(r^2), each of degree 2 in r^2 on
// [0, (pi/4)^2]: approximation errors < 2^-26.9 and 2^-30.6 absolute. The polynomials stay within
// [-1, 1] by construction (|sin r| <= 0.71; cos r = 1 minus a positive term, rounded), and
// cos(0) = 1 exactly.
void MathLowering::sincos_polynomials(Value* r, Value** s, Value** c) {
    Value* z = b_.CreateFMul(r, r);
    *s = fma(b_.CreateFMul(r, z), horner(z, {-0x1.555552p-3f, 0x1.110c28p-7f, -0x1.9ac9b0p-13f}), r);
    *c = fma(z, fma(z, horner(z, {0x1.555554p-5f, -0x1.6c12d2p-10f, 0x1.9bd89cp-16f}), splat(-0.5f)), splat(1.0f));
}

// sin, cos: the quadrant (q mod 4) picks one polynomial and its sign. Measured: 7.0e-8 = 2^-23.8
// absolute on [-pi, pi] (1.43 ULP), and 1.8e-8 |x| = 2^-25.7 |x| for pi < |x| < 2^22 (the bound is
// 2^-12 |x|). Beyond 2^22 (where |x| 2^-12 exceeds 1000) the result is in {0, +-1} with no
// significant bits. sin(+-0) returns x itself: the polynomial gives +0 for both (-0 + r^3 S(r^2),
// itself +0, is +0), where IEEE and the interpreter keep the sign.
Value* MathLowering::fast_sincos(Value* x, bool cosine) {
    Value *r, *quadrant, *s, *c;
    reduce_quadrant(x, false, &r, &quadrant);
    sincos_polynomials(r, &s, &c);
    // sin(x) = (s, c, -s, -c)[q mod 4], cos(x) = (c, -s, -c, s)[q mod 4].
    if (cosine) quadrant = b_.CreateAdd(quadrant, ints(1));
    Value* odd = b_.CreateICmpNE(b_.CreateAnd(quadrant, ints(1)), ints(0));
    Value* v = b_.CreateSelect(odd, c, s);
    Value* sign = b_.CreateShl(b_.CreateAnd(quadrant, ints(2)), ints(30));
    Value* result = as_floats(b_.CreateXor(as_ints(v), sign));
    return cosine ? result : b_.CreateSelect(b_.CreateFCmpOEQ(x, splat(0.0f)), x, result);
}

// tan = s/c in even quadrants, -c/s in odd ones, from the same reduction (with the exact quadrant)
// and polynomials: both have period pi. The polynomials' errors (s within 2^-23 relative, c within
// 2^-24) and the division's rounding give a few ULP (measured: 3.47); the reduction's error in the
// argument, e <= 2^-24 |r| + 2^-49 |q|, moves the result by e (1 + tan^2 x): the bound is max(4 ULP,
// 2^-48 |x| (1 + tan^2 x)), which next to a pole (where tan ~ -1/r) is a relative error of
// 2^-48 |x| / |r|. Past 2^22 (r = 0 x) the result is +-0 or +-inf. tan(+-0) returns x itself, as sin.
Value* MathLowering::fast_tan(Value* x) {
    Value *r, *quadrant, *s, *c;
    reduce_quadrant(x, true, &r, &quadrant);
    sincos_polynomials(r, &s, &c);
    Value* odd = b_.CreateICmpNE(b_.CreateAnd(quadrant, ints(1)), ints(0));
    Value* result = b_.CreateSelect(odd, b_.CreateFNeg(b_.CreateFDiv(c, s)), b_.CreateFDiv(s, c));
    return b_.CreateSelect(b_.CreateFCmpOEQ(x, splat(0.0f)), x, result);
}

// 1/sqrt(x) at width 16: y0 = rsqrt14(x) = (1 + d)/sqrt(x) with |d| < 2^-14, one Newton step
// y1 = y0 + y0/2 (1 - x y0^2), the residual in FMAs. The step leaves 1.5 d^2 < 2^-28.4 relative; the
// rounding of h = x y0 in the residual adds < u/2 (none with exact_residual, which also adds the
// product's rounding error back); y1's own rounding 0.5 ULP: < 1.1 ULP (< 0.6 ULP exact). Measured
// over every 7th float: 1.04 ULP, denormal x included. rsqrt14 gives +-inf for +-0, 0 for inf and NaN
// for x < 0; there the residual is NaN (0 inf) and y0 is the answer.
Value* MathLowering::fast_rsqrt(Value* x, bool exact_residual) {
    Value* y0 = avx512(llvm::Intrinsic::x86_avx512_rsqrt14_ps_512, {x});
    Value* h = b_.CreateFMul(x, y0);
    Value* e = fma(b_.CreateFNeg(h), y0, splat(1.0f));
    if (exact_residual) e = fma(b_.CreateFNeg(fma(x, y0, b_.CreateFNeg(h))), y0, e);
    Value* y1 = fma(b_.CreateFMul(y0, splat(0.5f)), e, y0);
    return b_.CreateSelect(b_.CreateFCmpUNO(y1, y1), y0, y1);
}

}  // namespace smash::jit
