#include "math.hpp"

#include <cmath>

#include <limits>

#include <llvm/IR/Intrinsics.h>
#include <llvm/IR/IntrinsicsX86.h>

#include "engine.hpp"
#include "smash/error.hpp"

namespace smash::jit {

using ir::Op;
using llvm::Value;

MathLowering::MathLowering(llvm::IRBuilder<>& b, llvm::Module& m, int width, ir::Tier tier)
    : b_(b), m_(m), width_(width), tier_(tier) {
    vf_ = llvm::FixedVectorType::get(b.getFloatTy(), width);
    vd_ = llvm::FixedVectorType::get(b.getDoubleTy(), width);
    vi_ = llvm::FixedVectorType::get(b.getInt32Ty(), width);
    has_fma_ = Engine::get().has_feature("fma");
    // SLEEF builds each function once with FMA (avx512f, avx2, and avx2128: AVX2's FMA on 4 lanes)
    // and once without (avx512fnofma, avx, sse4); within a family the results agree bit for bit
    // (checked over every float for sin, every 31st for cos, exp, exp2, log and log2, 2^27 random
    // pairs for pow; the kernels: tests/jit/width_agreement_test.cpp), across families not. So
    // every width takes the FMA family where the CPU has FMA, which widths 8 and 16 require: 4 lanes
    // call avx2128, not sse4, and agree with 8 and 16. Only a CPU without FMA (SSE4.1 alone) calls
    // sse4, whose results differ by up to an ULP (README, "Frames across SIMD widths").
    const bool avx2128 = has_fma_ && Engine::get().has_feature("avx2");
    isa_ = width == 16 ? "avx512f" : width == 8 ? "avx2" : avx2128 ? "avx2128" : "sse4";
    own_fast_ = tier == ir::Tier::Fast && has_fma_;
    avx512_ = width == 16;
}

Value* MathLowering::splat(float v) { return llvm::ConstantFP::get(vf_, v); }

Value* MathLowering::intrinsic(llvm::Intrinsic::ID id, Value* a) {
    return b_.CreateUnaryIntrinsic(id, a);
}

Value* MathLowering::to_double(const Value* a) { return b_.CreateFPExt(const_cast<Value*>(a), vd_); }
Value* MathLowering::to_float(Value* a) { return b_.CreateFPTrunc(a, vf_); }

// SLEEF's vector entry points: Sleef_<fn>f<W>_u<10 x ULP><isa>. The accurate tier uses the
// 1.0-ULP variants, the fast tier the 3.5-ULP ones where SLEEF has them.
Value* MathLowering::sleef(const char* fn, const char* ulp, Value* a, Value* b) {
    const std::string name = std::string("Sleef_") + fn + "f" + std::to_string(width_) + "_" + ulp + isa_;
    std::vector<llvm::Type*> params(b ? 2 : 1, vf_);
    llvm::FunctionCallee callee = m_.getOrInsertFunction(name, llvm::FunctionType::get(vf_, params, false));
    if (auto* f = llvm::dyn_cast<llvm::Function>(callee.getCallee())) {
        f->setDoesNotThrow();
        f->setDoesNotAccessMemory();
    }
    llvm::CallInst* call = b ? b_.CreateCall(callee, {a, b}) : b_.CreateCall(callee, {a});
    call->setDoesNotThrow();
    call->setDoesNotAccessMemory();
    return call;
}

// SLEEF's 1-ULP sin and cos reduce the argument one way when every lane of the call has |x| < 125
// and another way (for the whole call) as soon as one lane has not; the two differ by an ULP for
// 1-2% of arguments below 125. Which lanes share a call depends on the width, so each lane's
// way is made its own: where a step has both, the small lanes are computed again in a call where
// the large ones (and NaN) read 0, which goes the first way. The large lanes keep the
// second way, which is per lane from there on. (SLEEF's NaN results differ between its builds
// too, -NaN against +NaN for log of a negative number: kernel outputs store one NaN, see
// lower.cpp.)
Value* MathLowering::sleef_trig(const char* fn, Value* x) {
    Value* small = b_.CreateFCmpOLT(intrinsic(llvm::Intrinsic::fabs, x), splat(125.0f));
    Value* r[1] = {sleef(fn, "u10", x)};
    // Only a step with both kinds of lanes calls again.
    Value* mixed = b_.CreateAnd(b_.CreateOrReduce(small), b_.CreateOrReduce(b_.CreateNot(small)));
    when_any(b_, b_.CreateVectorSplat(width_, mixed), "sleef_mixed", r, 1, [&] {
        r[0] = b_.CreateSelect(small, sleef(fn, "u10", b_.CreateSelect(small, x, splat(0.0f))), r[0]);
    });
    return r[0];
}

// IEEE minimumNumber: a NaN operand loses, and min(-0, +0) = -0 in either order (OR of the bits of
// equal operands). llvm.minnum leaves the sign of zero unspecified, so it is not used.
namespace {

// A splat constant that is not NaN, and whether it is +0 / -0: against such an operand min and
// max need one ordered compare (a NaN x fails it and the constant wins), except for the zero of
// the wrong sign, where the equal-operands rule decides the sign.
bool splat_constant(Value* v, double& value) {
    auto* c = llvm::dyn_cast<llvm::Constant>(v);
    if (!c) return false;
    auto* f = llvm::dyn_cast_or_null<llvm::ConstantFP>(c->getSplatValue());
    if (!f || f->isNaN()) return false;
    value = f->getValueAPF().convertToFloat();
    return true;
}

}  // namespace

Value* MathLowering::min_number(Value* a, Value* b) {
    double k;
    if (splat_constant(a, k)) std::swap(a, b);
    if (splat_constant(b, k) && !(k == 0 && !std::signbit(k)))  // min(x, c): c non-NaN, not +0
        return b_.CreateSelect(b_.CreateFCmpOLT(a, b), a, b);
    Value* r = b_.CreateSelect(b_.CreateFCmpOLT(a, b), a, b);
    r = b_.CreateSelect(b_.CreateFCmpUNO(b, b), a, r);
    Value* bits = b_.CreateOr(b_.CreateBitCast(a, vi_), b_.CreateBitCast(b, vi_));
    return b_.CreateSelect(b_.CreateFCmpOEQ(a, b), b_.CreateBitCast(bits, vf_), r);
}

Value* MathLowering::max_number(Value* a, Value* b) {
    double k;
    if (splat_constant(a, k)) std::swap(a, b);
    if (splat_constant(b, k) && !(k == 0 && std::signbit(k)))  // max(x, c): c non-NaN, not -0
        return b_.CreateSelect(b_.CreateFCmpOGT(a, b), a, b);
    Value* r = b_.CreateSelect(b_.CreateFCmpOGT(a, b), a, b);
    r = b_.CreateSelect(b_.CreateFCmpUNO(b, b), a, r);
    Value* bits = b_.CreateAnd(b_.CreateBitCast(a, vi_), b_.CreateBitCast(b, vi_));
    return b_.CreateSelect(b_.CreateFCmpOEQ(a, b), b_.CreateBitCast(bits, vf_), r);
}

Value* MathLowering::elementwise(Op op, Value* a, Value* b, Value* c) {
    const bool fast = tier_ == ir::Tier::Fast;
    switch (op) {
    case Op::Neg: return b_.CreateFNeg(a);
    case Op::Add: return b_.CreateFAdd(a, b);
    case Op::Sub: return b_.CreateFSub(a, b);
    case Op::Mul: return b_.CreateFMul(a, b);
    // Correctly rounded in both tiers: on the CPUs measured (znver5) vdivps is faster than rcp14 and a
    // Newton step (0.042 against 0.059 ns per op at width 16), so the fast tier's 2.5 ULP buy nothing.
    case Op::Div: return b_.CreateFDiv(a, b);
    case Op::Abs: return intrinsic(llvm::Intrinsic::fabs, a);
    case Op::Floor: return intrinsic(llvm::Intrinsic::floor, a);
    case Op::Frac: {
        // x - floor(x) rounds up to 1 for tiny negative x; clamp to the float below 1.
        Value* r = b_.CreateFSub(a, intrinsic(llvm::Intrinsic::floor, a));
        return b_.CreateSelect(b_.CreateFCmpOGE(r, splat(1.0f)), splat(0x1.fffffep-1f), r);
    }
    case Op::Min: return min_number(a, b);
    case Op::Max: return max_number(a, b);
    case Op::Clamp: return min_number(max_number(a, b), c);
    case Op::Lerp: return b_.CreateFAdd(a, b_.CreateFMul(c, b_.CreateFSub(b, a)));
    case Op::Sqrt: return intrinsic(llvm::Intrinsic::sqrt, a);
    case Op::Rsqrt:
        // Accurate: one rounding of a double-precision 1/sqrt (< 0.5 ULP + 2^-29). Fast: rsqrt14 and a
        // Newton step at width 16 (fast_rsqrt), else two float roundings (< 1.5 ULP). Both keep
        // rsqrt(+0) = +inf and rsqrt(inf) = 0.
        if (fast && avx512_) return fast_rsqrt(a, false);
        if (fast) return b_.CreateFDiv(splat(1.0f), intrinsic(llvm::Intrinsic::sqrt, a));
        return to_float(b_.CreateFDiv(llvm::ConstantFP::get(vd_, 1.0), intrinsic(llvm::Intrinsic::sqrt, to_double(a))));
    // The fast tier's own polynomials need FMA; without it, SLEEF's 3.5-ULP functions serve.
    case Op::Exp:
        if (own_fast_) return fast_exp(a);
        if (fast) return sleef("exp2", "u35", b_.CreateFMul(a, splat(1.44269504088896341f)));
        return sleef("exp", "u10", a);
    case Op::Exp2: return own_fast_ ? fast_exp2(a) : sleef("exp2", fast ? "u35" : "u10", a);
    case Op::Log: return own_fast_ ? fast_log(a) : sleef("log", fast ? "u35" : "u10", a);
    case Op::Log2: return own_fast_ ? fast_log2(a) : sleef("log2", fast ? "u35" : "u10", a);
    case Op::Sin: return own_fast_ ? fast_sincos(a, false) : fast ? sleef("sin", "u35", a) : sleef_trig("sin", a);
    case Op::Cos: return own_fast_ ? fast_sincos(a, true) : fast ? sleef("cos", "u35", a) : sleef_trig("cos", a);
    case Op::Pow:
        if (Value* r = integer_pow(a, b)) return r;
        return own_fast_ ? fast_pow(a, b) : sleef("pow", "u10", a, b);
    case Op::Not: return b_.CreateNot(a);
    case Op::And: return b_.CreateAnd(a, b);
    case Op::Or: return b_.CreateOr(a, b);
    default: SMASH_ASSERT(false, "not an elementwise op");
    }
}

// pow(x, n) for a constant integer n, |n| <= 64 (a Phong exponent): repeated squaring in double,
// then one rounding to float: within 0.5 ULP plus ~2^-47 relative, in both tiers, and a few
// multiplies instead of a pow. The C99 special values come out of the arithmetic itself:
// pow(x, 0) = 1 even for NaN, signed zeros and infinities keep the parity of n, 1 / (+-0)^n is
// the infinity C99 asks for. Returns nullptr for any other exponent.
Value* MathLowering::integer_pow(Value* x, Value* y) {
    auto* c = llvm::dyn_cast<llvm::Constant>(y);
    auto* splat = c ? llvm::dyn_cast_or_null<llvm::ConstantFP>(c->getSplatValue()) : nullptr;
    if (!splat) return nullptr;
    const double e = splat->getValueAPF().convertToFloat();
    if (!(std::fabs(e) <= 64) || e != std::floor(e)) return nullptr;
    int n = int(std::fabs(e));
    Value* base = to_double(x);
    Value* r = llvm::ConstantFP::get(vd_, 1.0);
    for (bool first = true; n; n >>= 1) {
        if (n & 1) r = first ? base : b_.CreateFMul(r, base), first = false;
        if (n >> 1) base = b_.CreateFMul(base, base);
    }
    if (e < 0) r = b_.CreateFDiv(llvm::ConstantFP::get(vd_, 1.0), r);
    return to_float(r);
}

Value* MathLowering::compare(Op op, Value* a, Value* b) {
    switch (op) {
    case Op::Lt: return b_.CreateFCmpOLT(a, b);
    case Op::Le: return b_.CreateFCmpOLE(a, b);
    case Op::Gt: return b_.CreateFCmpOGT(a, b);
    case Op::Ge: return b_.CreateFCmpOGE(a, b);
    case Op::Eq: return b_.CreateFCmpOEQ(a, b);
    case Op::Ne: return b_.CreateFCmpUNE(a, b);
    default: SMASH_ASSERT(false, "not a comparison");
    }
}

// Accurate: products and sums in order, each rounded once (error <= gamma_n * sum |a_i b_i|).
// Fast: fused multiply-adds.
Value* MathLowering::dot(const Value* const* a, const Value* const* b, int n) {
    auto* a0 = const_cast<Value*>(a[0]);
    auto* b0 = const_cast<Value*>(b[0]);
    Value* s = b_.CreateFMul(a0, b0);
    for (int i = 1; i < n; ++i) {
        auto* ai = const_cast<Value*>(a[i]);
        auto* bi = const_cast<Value*>(b[i]);
        s = tier_ == ir::Tier::Fast
                ? b_.CreateIntrinsic(llvm::Intrinsic::fmuladd, {vf_}, {ai, bi, s})
                : b_.CreateFAdd(s, b_.CreateFMul(ai, bi));
    }
    return s;
}

// Scales a vector by a power of two chosen from its largest component's exponent e, so that
// the largest |v_i| lands in [1, 4) ([2^-23, 1) when it is denormal): the scaling is exact, |v|^2
// of up to 4 components neither under- nor overflows in float, and `inverse` undoes it. The scale's
// exponent field 254 - e is kept in [1, 253], so that scale and inverse are normal floats and an
// infinite or NaN component (e = 255) keeps its value: normalize then gives NaN for infinite
// components and 0 for finite ones, like the interpreter.
void MathLowering::prescale(const Value* const* a, int n, Value** v, Value** inverse) {
    Value* m = intrinsic(llvm::Intrinsic::fabs, const_cast<Value*>(a[0]));
    for (int i = 1; i < n; ++i) m = b_.CreateMaxNum(m, intrinsic(llvm::Intrinsic::fabs, const_cast<Value*>(a[i])));
    auto field = [&](int f) { return llvm::ConstantInt::get(vi_, static_cast<uint32_t>(f) << 23); };
    Value* exponent = b_.CreateAnd(b_.CreateBitCast(m, vi_), field(255));
    Value* scale_bits = b_.CreateSub(field(254), exponent);
    scale_bits = b_.CreateBinaryIntrinsic(llvm::Intrinsic::smax, scale_bits, field(1));
    scale_bits = b_.CreateBinaryIntrinsic(llvm::Intrinsic::smin, scale_bits, field(253));
    *inverse = b_.CreateBitCast(b_.CreateSub(field(254), scale_bits), vf_);
    Value* scale = b_.CreateBitCast(scale_bits, vf_);
    for (int i = 0; i < n; ++i) v[i] = b_.CreateFMul(const_cast<Value*>(a[i]), scale);
}

// Accurate: the squares and their sum in double, where float inputs can neither overflow nor
// underflow, then one rounding (<= 0.5 ULP + 2^-28). Fast: float on the pre-scaled vector, so that
// it neither overflows (above ~1.8e19) nor loses bits to denormal squares (below ~1e-19): sqrt's
// rounding (0.5 ULP) plus half the sum's relative error (gamma_n: < n/2 ULP), and one more
// rounding (0.5 ULP) where the result is denormal.
Value* MathLowering::length(const Value* const* a, int n) {
    if (tier_ == ir::Tier::Fast) {
        Value* v[4];
        Value* inverse = nullptr;
        prescale(a, n, v, &inverse);
        return b_.CreateFMul(intrinsic(llvm::Intrinsic::sqrt, dot(v, v, n)), inverse);
    }
    Value* s = nullptr;
    for (int i = 0; i < n; ++i) {
        Value* d = to_double(a[i]);
        Value* sq = b_.CreateFMul(d, d);
        s = s ? b_.CreateFAdd(s, sq) : sq;
    }
    return to_float(intrinsic(llvm::Intrinsic::sqrt, s));
}

// dot(normalize(a), normalize(b)), accurate tier: a.b / sqrt(|a|^2 |b|^2) in double, where float
// inputs can neither overflow nor underflow (|a|^2 |b|^2 of floats lies within 2^-600 .. 2^520),
// then one rounding (<= 0.5 ULP + 2^-50 relative: tighter than the two normalizes and the dot it
// replaces). 0 where a or b is the zero vector (normalize maps it to itself), NaN where either
// has a NaN or an infinite component, as the composition gives.
Value* MathLowering::cosine(const Value* const* a, const Value* const* b, int n) {
    Value *sa = nullptr, *sb = nullptr, *d = nullptr;
    for (int i = 0; i < n; ++i) {
        Value* x = to_double(a[i]);
        Value* y = to_double(b[i]);
        Value* xx = b_.CreateFMul(x, x);
        Value* yy = b_.CreateFMul(y, y);
        Value* xy = b_.CreateFMul(x, y);
        sa = sa ? b_.CreateFAdd(sa, xx) : xx;
        sb = sb ? b_.CreateFAdd(sb, yy) : yy;
        d = d ? b_.CreateFAdd(d, xy) : xy;
    }
    Value* p = b_.CreateFMul(sa, sb);
    Value* zero = llvm::ConstantFP::get(vd_, 0.0);
    Value* c = b_.CreateFDiv(d, intrinsic(llvm::Intrinsic::sqrt, p));
    return to_float(b_.CreateSelect(b_.CreateFCmpOEQ(p, zero), zero, c));
}

void MathLowering::normalize(const Value* const* a, int n, Value** out) {
    if (tier_ == ir::Tier::Accurate) {
        // Double precision: |x|^2 cannot under- or overflow. The double sqrt, divide and products
        // add < 2^-51 relative error before the final rounding: 0.5 ULP and a hair, one rounding in
        // effect. The same IEEE operations at every width, so the same bits: AVX-512's rsqrt14
        // estimate (whose bits no narrower width can reproduce) is not used here. The zero vector
        // maps to itself.
        Value* d[4];
        Value* s = nullptr;
        for (int i = 0; i < n; ++i) {
            d[i] = to_double(a[i]);
            Value* sq = b_.CreateFMul(d[i], d[i]);
            s = s ? b_.CreateFAdd(s, sq) : sq;
        }
        Value* zero = llvm::ConstantFP::get(vd_, 0.0);
        Value* inv = b_.CreateFDiv(llvm::ConstantFP::get(vd_, 1.0), intrinsic(llvm::Intrinsic::sqrt, s));
        Value* is_zero = b_.CreateFCmpOEQ(s, zero);
        for (int i = 0; i < n; ++i) out[i] = to_float(b_.CreateSelect(is_zero, zero, b_.CreateFMul(d[i], inv)));
        return;
    }
    // Fast: pre-scaled (see prescale), so that |x|^2 neither under- nor overflows, then multiplied
    // by a float 1/sqrt. Per component: half the sum's relative error (n/2 u), the sqrt and 1/x
    // roundings (together <= 1.5u: when one sits at the bottom of its binade the other sits at the
    // top) and the final 0.5 ULP: <= 4 ULP + O(u^2) for n = 4, the fast bound. At width 16 the
    // 1/sqrt is fast_rsqrt with an exact residual (<= 1.09u), so the bound is 3.6 ULP for n = 4.
    // The pre-scale is exact, so where every lane's |x|^2 is comfortably inside the normal range
    // the kernel skips it (one test per step) and gets the same bound.
    auto scaled = [&](const Value* const* v, Value** result) {
        Value* s = dot(v, v, n);
        Value* inv = avx512_ ? fast_rsqrt(s, true) : b_.CreateFDiv(splat(1.0f), intrinsic(llvm::Intrinsic::sqrt, s));
        Value* is_zero = b_.CreateFCmpOEQ(s, splat(0.0f));
        for (int i = 0; i < n; ++i)
            result[i] = b_.CreateSelect(is_zero, splat(0.0f), b_.CreateFMul(const_cast<Value*>(v[i]), inv));
        return s;
    };
    Value* s = dot(a, a, n);
    Value* in_range = b_.CreateAnd(b_.CreateFCmpOGE(s, splat(0x1p-100f)), b_.CreateFCmpOLE(s, splat(0x1p100f)));
    llvm::Function* fn = b_.GetInsertBlock()->getParent();
    auto* direct = llvm::BasicBlock::Create(b_.getContext(), "normalize.direct", fn);
    auto* rescaled = llvm::BasicBlock::Create(b_.getContext(), "normalize.prescale", fn);
    auto* join = llvm::BasicBlock::Create(b_.getContext(), "normalize.join", fn);
    b_.CreateCondBr(b_.CreateAndReduce(in_range), direct, rescaled);
    Value* fast_out[4];
    Value* slow_out[4];
    b_.SetInsertPoint(direct);
    scaled(a, fast_out);
    llvm::BasicBlock* direct_end = b_.GetInsertBlock();
    b_.CreateBr(join);
    b_.SetInsertPoint(rescaled);
    Value* v[4];
    Value* inverse = nullptr;
    prescale(a, n, v, &inverse);
    scaled(v, slow_out);
    llvm::BasicBlock* rescaled_end = b_.GetInsertBlock();
    b_.CreateBr(join);
    b_.SetInsertPoint(join);
    for (int i = 0; i < n; ++i) {
        llvm::PHINode* phi = b_.CreatePHI(vf_, 2);
        phi->addIncoming(fast_out[i], direct_end);
        phi->addIncoming(slow_out[i], rescaled_end);
        out[i] = phi;
    }
}

void MathLowering::cross(const Value* const* a, const Value* const* b, Value** out) {
    auto x = [&](int i, int j) {
        return b_.CreateFMul(const_cast<Value*>(a[i]), const_cast<Value*>(b[j]));
    };
    out[0] = b_.CreateFSub(x(1, 2), x(2, 1));
    out[1] = b_.CreateFSub(x(2, 0), x(0, 2));
    out[2] = b_.CreateFSub(x(0, 1), x(1, 0));
}

void MathLowering::unpack_u16(Value* word, Value** lo_hi) {
    Value* bits = b_.CreateBitCast(word, vi_);
    lo_hi[0] = b_.CreateUIToFP(b_.CreateAnd(bits, llvm::ConstantInt::get(vi_, 0xffff)), vf_);
    lo_hi[1] = b_.CreateUIToFP(b_.CreateLShr(bits, llvm::ConstantInt::get(vi_, 16)), vf_);
}

Value* MathLowering::pack_u16(Value* lo, Value* hi) {
    auto to_u16 = [&](Value* x) {
        Value* r = b_.CreateSelect(b_.CreateFCmpOGT(x, splat(0.0f)), x, splat(0.0f));  // NaN -> 0
        r = b_.CreateSelect(b_.CreateFCmpOGT(r, splat(65535.0f)), splat(65535.0f), r);
        return b_.CreateFPToUI(intrinsic(llvm::Intrinsic::roundeven, r), vi_);
    };
    Value* word = b_.CreateOr(to_u16(lo), b_.CreateShl(to_u16(hi), llvm::ConstantInt::get(vi_, 16)));
    return b_.CreateBitCast(word, vf_);
}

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
    Value* q = horner(f, {0x1.62e430p-1f, 0x1.ebfbe0p-3f, 0x1.c6af6cp-5f, 0x1.3b2a54p-7f, 0x1.5f0890p-10f,
                          0x1.44138ap-13f});
    return scale_by_pow2(fma(f, q, splat(1.0f)), k, k_bits);
}

// exp: k = round(x log2 e), r = x - k ln 2 in two FMA steps (Cody-Waite). x - k ln2_hi is exact:
// for k != 0 both are multiples of 2^-25 (ln2_hi = float(ln 2) ends in zero bits) and |r| < 0.35 fits
// in 24 bits at that spacing; the ln2_lo step rounds once, relative to r. e^r = 1 + r Q(r), Q of degree 5: approximation error
// < 2^-26.5 relative, evaluation < 0.6 ULP. Measured: 0.98 ULP (0.84 ULP of the denormal spacing
// for results below 2^-126) over 2^25 random arguments and every 7th float. x is clamped to
// [-104, 89], where e^x is 0 and inf in float.
Value* MathLowering::fast_exp(Value* x) {
    x = keep_in(x, -104.0f, 89.0f);
    Value *k, *k_bits;
    round_to_int(b_.CreateFMul(x, splat(0x1.715476p+0f)), &k, &k_bits);
    Value* r = fma(k, splat(-0x1.62e430p-1f), x);
    r = fma(k, splat(0x1.05c610p-29f), r);  // -(ln 2 - ln2_hi)
    Value* q = horner(r, {0x1.000000p+0f, 0x1.000000p-1f, 0x1.55547cp-3f, 0x1.5554eap-5f, 0x1.123d82p-7f,
                          0x1.6d4316p-10f});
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

Value* MathLowering::lod_log2(Value* x) { return has_fma_ ? fast_log2(x) : sleef("log2", "u10", x); }

Value* MathLowering::mul_add(Value* a, Value* b, Value* c) {
    return has_fma_ ? fma(a, b, c) : b_.CreateFAdd(b_.CreateFMul(a, b), c);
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

// sin, cos: q = round(x 2/pi), r = x - q pi/2 in two FMA steps (|r| <= pi/4 + 2^-22 |x|; the step
// leaves 1.7e-15 |q| of pi/2 out), then sin(r) = r + r^3 S(r^2) and cos(r) = 1 - r^2/2 + r^4 C(r^2),
// each of degree 2 in r^2 on [0, (pi/4)^2]: approximation errors < 2^-26.9 and 2^-30.6 absolute; the
// quadrant (q mod 4) picks one and its sign. The polynomials stay within [-1, 1] by construction
// (|sin r| <= 0.71; cos r = 1 minus a positive term, rounded), and cos(0) = 1 exactly. Measured:
// 7.0e-8 = 2^-23.8 absolute on [-pi, pi] (1.43 ULP), and 1.8e-8 |x| = 2^-25.7 |x| for pi < |x| < 2^22
// (the bound is 2^-12 |x|). Beyond 2^22 (where |x| 2^-12 exceeds 1000) r is replaced by 0 x: a result
// in {0, +-1} with no significant bits, and NaN for inf and NaN. sin(+-0) returns x itself: the
// polynomial gives +0 for both (-0 + r^3 S(r^2), itself +0, is +0), where IEEE and the interpreter
// keep the sign.
Value* MathLowering::fast_sincos(Value* x, bool cosine) {
    Value* shifted = b_.CreateFAdd(b_.CreateFMul(x, splat(0x1.45f306p-1f)), splat(0x1.8p23f));
    Value* q = b_.CreateFSub(shifted, splat(0x1.8p23f));
    Value* quadrant = as_ints(shifted);  // q in the low bits
    Value* r = fma(q, splat(-0x1.921fb6p+0f), x);
    r = fma(q, splat(0x1.777a5cp-25f), r);  // -(pi/2 - pio2_hi)
    Value* in_range = b_.CreateFCmpOLT(intrinsic(llvm::Intrinsic::fabs, x), splat(0x1p22f));
    r = b_.CreateSelect(in_range, r, b_.CreateFMul(x, splat(0.0f)));
    Value* z = b_.CreateFMul(r, r);
    Value* s = fma(b_.CreateFMul(r, z), horner(z, {-0x1.555552p-3f, 0x1.110c28p-7f, -0x1.9ac9b0p-13f}), r);
    Value* c = fma(z, fma(z, horner(z, {0x1.555554p-5f, -0x1.6c12d2p-10f, 0x1.9bd89cp-16f}), splat(-0.5f)),
                   splat(1.0f));
    // sin(x) = (s, c, -s, -c)[q mod 4], cos(x) = (c, -s, -c, s)[q mod 4].
    if (cosine) quadrant = b_.CreateAdd(quadrant, ints(1));
    Value* odd = b_.CreateICmpNE(b_.CreateAnd(quadrant, ints(1)), ints(0));
    Value* v = b_.CreateSelect(odd, c, s);
    Value* sign = b_.CreateShl(b_.CreateAnd(quadrant, ints(2)), ints(30));
    Value* result = as_floats(b_.CreateXor(as_ints(v), sign));
    return cosine ? result : b_.CreateSelect(b_.CreateFCmpOEQ(x, splat(0.0f)), x, result);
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
