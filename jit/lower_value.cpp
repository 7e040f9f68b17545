// The value ops of a kernel body, component by component: inputs, uniforms, outputs, variables,
// tuples, and the calls into MathLowering and TextureLowering.
#include <llvm/IR/IntrinsicInst.h>
#include <llvm/IR/Intrinsics.h>

#include "lowering.hpp"
#include "lowering_rules.hpp"

namespace smash::jit {

using ir::Op;
using llvm::Value;

// Whether v's bits are those of inputs, uniforms or constants, chosen (select) or with the sign
// set or cleared (neg, abs): the same at every width, NaN payloads included.
bool Lowering::bits_kept(Value* v) const {
    if (llvm::isa<llvm::Constant>(v) || passed_through_.count(v)) return true;
    if (auto* s = llvm::dyn_cast<llvm::SelectInst>(v))
        return bits_kept(s->getTrueValue()) && bits_kept(s->getFalseValue());
    if (auto* u = llvm::dyn_cast<llvm::UnaryOperator>(v))
        return u->getOpcode() == llvm::Instruction::FNeg && bits_kept(u->getOperand(0));
    if (auto* c = llvm::dyn_cast<llvm::IntrinsicInst>(v))
        return c->getIntrinsicID() == llvm::Intrinsic::fabs && bits_kept(c->getArgOperand(0));
    return false;
}

// What an output word stores. In the accurate tier a NaN that arithmetic or a library function
// made is stored as the default quiet NaN: x86 passes on the first operand's NaN, and instruction
// selection orders the operands of commutative ops differently at different widths, so that the
// sign or payload of a NaN from two NaN operands (a dot product of two NaN vectors) would depend
// on the width; SLEEF's builds return different NaNs too. Values whose bits are kept (bits_kept:
// data carried in a float word, a select of inputs) are stored as they are.
Value* Lowering::output_value(Value* v) {
    if (p_.tier != ir::Tier::Accurate || bits_kept(v)) return v;
    auto* vi = llvm::FixedVectorType::get(b_.getInt32Ty(), width_);
    Value* canonical = llvm::ConstantInt::get(vi, 0x7fc00000u);
    Value* bits = b_.CreateSelect(b_.CreateFCmpUNO(v, v), canonical, b_.CreateBitCast(v, vi));
    return b_.CreateBitCast(bits, v->getType());
}

void Lowering::lower_value(size_t v) {
    const ir::Inst& i = p_.insts[v];
    Components& r = vals_[v];
    auto arg = [&](int a) -> Components& { return vals_[i.args[a]]; };
    auto arg_width = [&](int a) { return p_.insts[i.args[a]].type.width; };
    llvm::VectorType* vf = math_.vf();
    switch (i.op) {
    case Op::Const: break;
    case Op::Uniform:
        // Loaded where used, inside the chunk loop: x86 folds the broadcast into the arithmetic
        // ({1to16} operands), where splats hoisted out of the loop would need a register each and
        // spill once a shader has a few dozen uniforms.
        for (int c = 0; c < i.type.width; ++c) {
            Value* at = b_.CreateConstInBoundsGEP1_64(b_.getFloatTy(), fn_->getArg(2), i.slot + c);
            vals_[v][c] = b_.CreateVectorSplat(width_, b_.CreateLoad(b_.getFloatTy(), at));
            passed_through_.insert(vals_[v][c]);
        }
        break;
    case Op::Input:
        if (i.packed) {
            math_.unpack_u16(loaded_[i.slot], r.data());
        } else {
            for (int c = 0; c < i.type.width; ++c) passed_through_.insert(r[c] = loaded_[i.slot + c]);
        }
        break;
    case Op::Output:
        if (i.packed) {
            stores_.emplace_back(i.slot, math_.pack_u16(arg(0)[0], arg(0)[1]));
        } else {
            for (int c = 0; c < arg_width(0); ++c) stores_.emplace_back(i.slot + c, output_value(arg(0)[c]));
        }
        break;
    case Op::Load:
        for (int c = 0; c < i.type.width; ++c)
            r[c] = b_.CreateLoad(i.type.is_bool() ? static_cast<llvm::Type*>(vbool_) : vf, vars_[i.slot][c]);
        break;
    case Op::Store:
        for (int c = 0; c < arg_width(0); ++c) {
            llvm::AllocaInst* slot = vars_[i.slot][c];
            Value* old = b_.CreateLoad(slot->getAllocatedType(), slot);
            b_.CreateStore(b_.CreateSelect(exec_, arg(0)[c], old), slot);
        }
        break;
    case Op::Construct: {
        int k = 0;
        for (int a = 0; a < i.nargs; ++a)
            for (int c = 0; c < arg_width(a); ++c) r[k++] = arg(a)[c];
        break;
    }
    case Op::Swizzle:
        for (int c = 0; c < i.type.width; ++c) r[c] = arg(0)[i.swz[c]];
        break;
    case Op::Select:
        for (int c = 0; c < i.type.width; ++c) r[c] = b_.CreateSelect(arg(0)[c], arg(1)[c], arg(2)[c]);
        break;
    case Op::Dot: {
        // The cosine of two vectors (dot of two normalizes, as in N.H): one square root and one
        // division in the accurate tier instead of two each; the normalizes, if nothing else reads
        // them, are dead code.
        if (fused_cosine(p_, i)) {
            const ir::Inst& a = p_.insts[i.args[0]];
            const ir::Inst& b = p_.insts[i.args[1]];
            r[0] = math_.cosine(vals_[a.args[0]].data(), vals_[b.args[0]].data(), arg_width(0));
            break;
        }
        r[0] = math_.dot(arg(0).data(), arg(1).data(), arg_width(0));
        break;
    }
    case Op::Cross: math_.cross(arg(0).data(), arg(1).data(), r.data()); break;
    case Op::Length: r[0] = math_.length(arg(0).data(), arg_width(0)); break;
    case Op::Normalize: math_.normalize(arg(0).data(), arg_width(0), r.data()); break;
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge:
    case Op::Eq:
    case Op::Ne:
        for (int c = 0; c < i.type.width; ++c) r[c] = math_.compare(i.op, arg(0)[c], arg(1)[c]);
        break;
    case Op::DerivX:
    case Op::DerivY:
        for (int c = 0; c < i.type.width; ++c) r[c] = tex_.derivative(i.op, arg(0)[c]);
        break;
    case Op::Lod:
        r[0] = tex_.lod(p_.textures[i.slot], fn_->getArg(2), arg(0).data(), arg(1).data(), arg_width(0));
        break;
    case Op::Sample: tex_.sample(p_.textures[i.slot], fn_->getArg(2), arg(0).data(), arg(1)[0], r.data()); break;
    case Op::Noise: r[0] = tex_.noise(arg(0).data(), arg_width(0)); break;
    case Op::NoiseGrad: tex_.noise_gradient(arg(0).data(), arg_width(0), r.data()); break;
    case Op::Octave:
    case Op::OctaveGrad:
        if (!lowered_early_[v]) lower_octave(v);
        break;
    default:
        SMASH_ASSERT(ir::op_is_elementwise(i.op), "unlowered op");
        for (int c = 0; c < i.type.width; ++c)
            r[c] = math_.elementwise(i.op, arg(0)[c], i.nargs > 1 ? arg(1)[c] : nullptr,
                                     i.nargs > 2 ? arg(2)[c] : nullptr);
    }
}

}  // namespace smash::jit
