// The math ops' dispatch per tier (MathLowering::elementwise, compare), the accurate tier's SLEEF
// calls, IEEE min/max and the integer-exponent pow; geometry, packing and the fast tier's own
// polynomials are in geometry.cpp, packing.cpp and fast_math.cpp.
#include "math.hpp"

#include <cmath>

#include <string>
#include <vector>

#include <llvm/IR/Intrinsics.h>

#include "engine.hpp"
#include "lowering_rules.hpp"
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

Value* MathLowering::intrinsic(llvm::Intrinsic::ID id, Value* a) { return b_.CreateUnaryIntrinsic(id, a); }

Value* MathLowering::to_double(const Value* a) { return b_.CreateFPExt(const_cast<Value*>(a), vd_); }

Value* MathLowering::to_float(Value* a) { return b_.CreateFPTrunc(a, vf_); }

// SLEEF's vector entry points: Sleef_<fn>f<W>_u<10 x ULP><isa>, fn the op's entry in the lib column
// of ir/op.hpp (which is also what jit/loader.cpp resolves). The accurate tier uses the 1.0-ULP
// variants, the fast tier the 3.5-ULP ones where SLEEF has them.
Value* MathLowering::sleef(Op op, const char* ulp, Value* a, Value* b) {
    const ir::OpLibrary& lib = ir::op_info(op).library;
    SMASH_ASSERT(!lib.sleef.empty() && (std::string_view(ulp) == "u10" || lib.fast_variant),
                 "a SLEEF call missing from the lib column of ir/op.hpp");
    const std::string name = "Sleef_" + std::string(lib.sleef) + "f" + std::to_string(width_) + "_" + ulp + isa_;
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

// SLEEF's 1-ULP trigonometric functions reduce the argument one way when every lane of the call
// has |x| < 125 and another way (for the whole call) as soon as one lane has not; the two differ
// by an ULP for 1-2% of arguments below 125. Which lanes share a call depends on the width, so
// each lane's way is made its own: where a step has both, the small lanes are computed again in a
// call where the large ones (and NaN) read 0, which goes the first way. The large lanes keep the
// second way, which is per lane from there on. (SLEEF's NaN results differ between its builds
// too, -NaN against +NaN for log of a negative number: kernel outputs store one NaN, see
// lower_value.cpp.)
Value* MathLowering::sleef_trig(Op fn, Value* x) {
    Value* small = b_.CreateFCmpOLT(intrinsic(llvm::Intrinsic::fabs, x), splat(125.0f));
    Value* r[1] = {sleef(fn, "u10", x)};
    // Only a step with both kinds of lanes calls again.
    Value* mixed = b_.CreateAnd(b_.CreateOrReduce(small), b_.CreateOrReduce(b_.CreateNot(small)));
    when_any(b_, b_.CreateVectorSplat(width_, mixed), "sleef_mixed", r, 1,
             [&] { r[0] = b_.CreateSelect(small, sleef(fn, "u10", b_.CreateSelect(small, x, splat(0.0f))), r[0]); });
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
        if (fast) return sleef(Op::Exp2, "u35", b_.CreateFMul(a, splat(1.44269504088896341f)));
        return sleef(Op::Exp, "u10", a);
    case Op::Exp2: return own_fast_ ? fast_exp2(a) : sleef(Op::Exp2, fast ? "u35" : "u10", a);
    case Op::Log: return own_fast_ ? fast_log(a) : sleef(Op::Log, fast ? "u35" : "u10", a);
    case Op::Log2: return own_fast_ ? fast_log2(a) : sleef(Op::Log2, fast ? "u35" : "u10", a);
    case Op::Sin: return own_fast_ ? fast_sincos(a, false) : fast ? sleef(op, "u35", a) : sleef_trig(op, a);
    case Op::Cos: return own_fast_ ? fast_sincos(a, true) : fast ? sleef(op, "u35", a) : sleef_trig(op, a);
    case Op::Tan: return own_fast_ ? fast_tan(a) : fast ? sleef(op, "u35", a) : sleef_trig(op, a);
    case Op::Pow:
        if (Value* r = integer_pow(a, b)) return r;
        return own_fast_ ? fast_pow(a, b) : sleef(Op::Pow, "u10", a, b);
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
    if (!integer_exponent(e)) return nullptr;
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

Value* MathLowering::lod_log2(Value* x) { return has_fma_ ? fast_log2(x) : sleef(Op::Log2, "u10", x); }

Value* MathLowering::mul_add(Value* a, Value* b, Value* c) {
    return has_fma_ ? fma(a, b, c) : b_.CreateFAdd(b_.CreateFMul(a, b), c);
}

}  // namespace smash::jit
