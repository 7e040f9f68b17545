// Lowering of the geometry ops (dot, cross, length, normalize and the cosine of two normalizes)
// per tier, with the power-of-two pre-scaling that keeps |x|^2 in range.
#include "math.hpp"

#include <llvm/IR/Intrinsics.h>

namespace smash::jit {

using llvm::Value;

// Accurate: products and sums in order, each rounded once (error <= gamma_n * sum |a_i b_i|).
// Fast: fused multiply-adds.
Value* MathLowering::dot(const Value* const* a, const Value* const* b, int n) {
    auto* a0 = const_cast<Value*>(a[0]);
    auto* b0 = const_cast<Value*>(b[0]);
    Value* s = b_.CreateFMul(a0, b0);
    for (int i = 1; i < n; ++i) {
        auto* ai = const_cast<Value*>(a[i]);
        auto* bi = const_cast<Value*>(b[i]);
        s = tier_ == ir::Tier::Fast ? b_.CreateIntrinsic(llvm::Intrinsic::fmuladd, {vf_}, {ai, bi, s})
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
        // |x|^2 in double (the squares exact, the sums within 2^-52 relative: no under- or
        // overflow for float inputs), rounded once to float; then x_i / sqrt of it in float. The
        // float rounding of |x|^2 (<= u relative) is halved by the square root, which rounds once
        // (u), and the division rounds once (0.5 ULP): < 2 ULP per component (docs/precision.md
        // derives it), with no double square root or divide. That holds where the rounded |x|^2
        // is a normal float, [2^-126, 2^127] here; a step with a lane outside it (tiny, huge,
        // zero, infinite or NaN vectors) also computes the double-precision x / |x| (0.5 ULP, the
        // zero vector to itself) and takes it in those lanes only, so each lane's bits depend on
        // its own vector alone: the same at every width, as the interpreter gives them.
        Value* d[4];
        Value* s = nullptr;
        for (int i = 0; i < n; ++i) {
            d[i] = to_double(a[i]);
            Value* sq = b_.CreateFMul(d[i], d[i]);
            s = s ? b_.CreateFAdd(s, sq) : sq;
        }
        Value* sf = to_float(s);
        Value* r = intrinsic(llvm::Intrinsic::sqrt, sf);
        Value* direct[4];
        for (int i = 0; i < n; ++i) direct[i] = b_.CreateFDiv(const_cast<Value*>(a[i]), r);
        Value* normal = b_.CreateAnd(b_.CreateFCmpOGE(sf, splat(0x1p-126f)), b_.CreateFCmpOLE(sf, splat(0x1p127f)));
        llvm::Function* fn = b_.GetInsertBlock()->getParent();
        llvm::BasicBlock* entry = b_.GetInsertBlock();
        auto* rare = llvm::BasicBlock::Create(b_.getContext(), "normalize.double", fn);
        auto* join = llvm::BasicBlock::Create(b_.getContext(), "normalize.join", fn);
        b_.CreateCondBr(b_.CreateAndReduce(normal), join, rare);
        b_.SetInsertPoint(rare);
        Value* zero = llvm::ConstantFP::get(vd_, 0.0);
        Value* inv = b_.CreateFDiv(llvm::ConstantFP::get(vd_, 1.0), intrinsic(llvm::Intrinsic::sqrt, s));
        Value* is_zero = b_.CreateFCmpOEQ(s, zero);
        Value* mixed[4];
        for (int i = 0; i < n; ++i)
            mixed[i] =
                b_.CreateSelect(normal, direct[i], to_float(b_.CreateSelect(is_zero, zero, b_.CreateFMul(d[i], inv))));
        join_from(join, direct, entry, mixed, n, out);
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
    join_from(join, fast_out, direct_end, slow_out, n, out);
}

void MathLowering::join_from(llvm::BasicBlock* join, Value* const* a, llvm::BasicBlock* from_a, Value* const* b, int n,
                             Value** out) {
    llvm::BasicBlock* from_b = b_.GetInsertBlock();
    b_.CreateBr(join);
    b_.SetInsertPoint(join);
    for (int i = 0; i < n; ++i) {
        llvm::PHINode* phi = b_.CreatePHI(vf_, 2);
        phi->addIncoming(a[i], from_a);
        phi->addIncoming(b[i], from_b);
        out[i] = phi;
    }
}

void MathLowering::cross(const Value* const* a, const Value* const* b, Value** out) {
    auto x = [&](int i, int j) { return b_.CreateFMul(const_cast<Value*>(a[i]), const_cast<Value*>(b[j])); };
    out[0] = b_.CreateFSub(x(1, 2), x(2, 1));
    out[1] = b_.CreateFSub(x(2, 0), x(0, 2));
    out[2] = b_.CreateFSub(x(0, 1), x(1, 0));
}

}  // namespace smash::jit
