// Param2us packing: a packed word (two u16 values as float bits) to two floats, and back.
#include "math.hpp"

#include <llvm/IR/Intrinsics.h>

namespace smash::jit {

using llvm::Value;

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

}  // namespace smash::jit
