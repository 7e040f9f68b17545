// ir::Program -> an LLVM module holding one SoA kernel function: the function's signature and
// attributes, and the kernel's chunk loop (masks, input loads, output stores, counters).
#include "lower.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <llvm/IR/Intrinsics.h>

#include "lowering.hpp"

namespace smash::jit {

using ir::Op;
using llvm::Value;

void Lowering::run() {
    llvm::Type* ptr = b_.getPtrTy();
    llvm::Type* i64 = b_.getInt64Ty();
    llvm::Type* i32 = b_.getInt32Ty();
    Value* in_arg = fn_->getArg(0);
    Value* out_arg = fn_->getArg(1);
    Value* n_arg = fn_->getArg(3);
    Value* mask_arg = fn_->getArg(4);

    // Allocas get a block of their own, closed last, so control flow lowered later can still add
    // variables and masks there (where mem2reg looks for them).
    auto* allocas = block("allocas");
    auto* entry = block("entry");
    auto* chunk = block("chunk");
    auto* exit = block("exit");
    b_.SetInsertPoint(entry);
    alloca_b_.SetInsertPoint(allocas);
    llvm::VectorType* vf = math_.vf();

    // Entry: word pointers, uniform splats, constants, variables, and a one-word all-ones mask
    // for mask == null.
    std::map<int, Value*> in_ptr;
    auto word_ptr = [&](Value* table, int k) {
        return b_.CreateLoad(ptr, b_.CreateConstInBoundsGEP1_64(ptr, table, k), "word" + std::to_string(k));
    };
    hits_ = entry_alloca(i64, "limit_hits");
    skips_ = entry_alloca(i64, "octaves_skipped");
    for (const ir::Type& t : p_.vars) {
        std::array<llvm::AllocaInst*, 4> a{};
        for (int c = 0; c < t.width; ++c)
            a[c] = entry_alloca(t.is_bool() ? static_cast<llvm::Type*>(vbool_) : vf, "var");
        vars_.push_back(a);
    }
    for (size_t v = 0; v < p_.insts.size(); ++v) {
        const ir::Inst& i = p_.insts[v];
        if (i.op == Op::Input) {
            const int words = i.packed ? 1 : i.type.width;
            for (int k = i.slot; k < i.slot + words; ++k)
                if (!in_ptr.count(k)) in_ptr[k] = word_ptr(in_arg, k);
        } else if (i.op == Op::Output) {
            const int words = i.packed ? 1 : p_.insts[i.args[0]].type.width;
            for (int k = i.slot; k < i.slot + words; ++k) out_ptr_[k] = word_ptr(out_arg, k);
        } else if (i.op == Op::Const) {
            for (int c = 0; c < i.type.width; ++c)
                vals_[v][c] = i.type.is_bool() ? llvm::ConstantInt::get(vbool_, i.imm[c] != 0 ? 1 : 0)
                                               : llvm::ConstantFP::get(vf, i.imm[c]);
        }
    }
    b_.CreateStore(b_.getInt64(0), hits_);
    b_.CreateStore(b_.getInt64(0), skips_);
    // An octave's gradient (analytic derivatives of a turbulence) is lowered with the octave
    // when both are at the top level with the same operands: one noise evaluation, one branch.
    octave_grad_of_.assign(p_.insts.size(), SIZE_MAX);
    lowered_early_.assign(p_.insts.size(), false);
    {
        int depth = 0;
        std::vector<size_t> top_octaves;
        for (size_t v = 0; v < p_.insts.size(); ++v) {
            const ir::Inst& i = p_.insts[v];
            if (i.op == Op::If || i.op == Op::Loop) ++depth;
            if (i.op == Op::EndIf || i.op == Op::EndLoop) --depth;
            if (depth > 0) continue;
            if (i.op == Op::Octave) top_octaves.push_back(v);
            if (i.op != Op::OctaveGrad) continue;
            for (size_t o : top_octaves) {
                const ir::Inst& a = p_.insts[o];
                if (octave_grad_of_[o] == SIZE_MAX && a.nargs == i.nargs && a.args == i.args && a.imm == i.imm) {
                    octave_grad_of_[o] = v;
                    lowered_early_[v] = true;
                    break;
                }
            }
        }
    }
    Value* ones = entry_alloca(i32, "all_lanes");
    b_.CreateStore(b_.getInt32(0xffffffffu), ones);
    Value* has_mask = b_.CreateICmpNE(mask_arg, llvm::ConstantPointerNull::get(llvm::PointerType::get(ctx_, 0)));
    Value* mask_base = b_.CreateSelect(has_mask, mask_arg, ones);
    b_.CreateCondBr(b_.CreateICmpEQ(n_arg, b_.getInt64(0)), exit, chunk);

    // The chunk loop.
    b_.SetInsertPoint(chunk);
    llvm::PHINode* lane0 = b_.CreatePHI(i64, 2, "lane0");
    lane0->addIncoming(b_.getInt64(0), entry);
    Value* remaining = b_.CreateSub(n_arg, lane0);
    Value* live = b_.CreateTrunc(b_.CreateBinaryIntrinsic(llvm::Intrinsic::umin, remaining, b_.getInt64(width_)), i32);
    std::vector<llvm::Constant*> iota;
    for (int l = 0; l < width_; ++l) iota.push_back(b_.getInt32(l));
    Value* tail = b_.CreateICmpULT(llvm::ConstantVector::get(iota), b_.CreateVectorSplat(width_, live), "tail");
    Value* word_index = b_.CreateSelect(has_mask, b_.CreateLShr(lane0, 5), b_.getInt64(0));
    Value* mask_word = b_.CreateLoad(i32, b_.CreateInBoundsGEP(i32, mask_base, word_index));
    Value* shifted = b_.CreateLShr(mask_word, b_.CreateTrunc(b_.CreateAnd(lane0, 31), i32));
    // The bits to lanes: a mask-register move at 16 lanes (AVX-512); below, each lane tests its bit
    // of the word broadcast (three vector instructions where an i8 -> <8 x i1> cast took ~30).
    Value* active;
    if (width_ == 16) {
        active = b_.CreateBitCast(b_.CreateTrunc(shifted, b_.getIntNTy(width_)), vbool_);
    } else {
        std::vector<llvm::Constant*> bits;
        for (int l = 0; l < width_; ++l) bits.push_back(b_.getInt32(1u << l));
        active = b_.CreateICmpNE(b_.CreateAnd(b_.CreateVectorSplat(width_, shifted), llvm::ConstantVector::get(bits)),
                                 llvm::ConstantAggregateZero::get(llvm::FixedVectorType::get(i32, width_)));
    }
    Value* store_mask = b_.CreateAnd(tail, active, "store_mask");
    // Lanes in range but masked off are helper lanes when the program takes derivatives: they run
    // everything, control flow and variable stores included, so that ddx/ddy of any value see
    // their quad neighbours' values (a variable a helper never stored would be undefined); only
    // their outputs stay untouched. Without derivatives nothing reads them and they run nothing.
    bool derivatives = false;
    for (const ir::Inst& i : p_.insts) derivatives = derivatives || i.op == Op::DerivX || i.op == Op::DerivY;
    exec_ = derivatives ? tail : store_mask;
    active_ = store_mask;
    // Every variable starts at 0 in every lane, as in the interpreter: a load no store reached
    // (one assigned only in a loop body no lane ran) reads 0, not what an earlier chunk left.
    for (const auto& slots : vars_)
        for (llvm::AllocaInst* slot : slots)
            if (slot) b_.CreateStore(llvm::Constant::getNullValue(slot->getAllocatedType()), slot);

    // Inputs: plain loads for a whole chunk, masked ones (zeros past n) for the last, partial one.
    const llvm::Align align(4);
    Value* zero = llvm::ConstantAggregateZero::get(vf);
    {
        auto* whole = block("in.whole");
        auto* part = block("in.part");
        auto* body = block("body");
        b_.CreateCondBr(b_.CreateICmpUGE(remaining, b_.getInt64(width_)), whole, part);
        std::map<int, Value*> plain, masked;
        b_.SetInsertPoint(whole);
        for (auto& [k, base] : in_ptr)
            plain[k] = b_.CreateAlignedLoad(vf, b_.CreateInBoundsGEP(b_.getFloatTy(), base, lane0), align);
        b_.CreateBr(body);
        b_.SetInsertPoint(part);
        for (auto& [k, base] : in_ptr)
            masked[k] = b_.CreateMaskedLoad(vf, b_.CreateInBoundsGEP(b_.getFloatTy(), base, lane0), align, tail, zero);
        b_.CreateBr(body);
        b_.SetInsertPoint(body);
        for (auto& [k, base] : in_ptr) {
            llvm::PHINode* phi = b_.CreatePHI(vf, 2, "in" + std::to_string(k));
            phi->addIncoming(plain[k], whole);
            phi->addIncoming(masked[k], part);
            loaded_[k] = phi;
        }
    }

    for (size_t v = 0; v < p_.insts.size(); ++v) {
        if (ir::op_is_control(p_.insts[v].op)) lower_control(p_.insts[v]);
        else lower_value(v);
    }
    // Outputs: plain stores where every lane of the chunk is stored, masked ones otherwise (masked
    // stores are microcoded on some x86 cores).
    {
        auto* whole = block("out.whole");
        auto* part = block("out.part");
        auto* done = block("out.done");
        b_.CreateCondBr(b_.CreateAndReduce(store_mask), whole, part);
        b_.SetInsertPoint(whole);
        for (auto& [k, value] : stores_)
            b_.CreateAlignedStore(value, b_.CreateInBoundsGEP(b_.getFloatTy(), out_ptr_[k], lane0), align);
        b_.CreateBr(done);
        b_.SetInsertPoint(part);
        for (auto& [k, value] : stores_)
            b_.CreateMaskedStore(value, b_.CreateInBoundsGEP(b_.getFloatTy(), out_ptr_[k], lane0), align, store_mask);
        b_.CreateBr(done);
        b_.SetInsertPoint(done);
    }

    Value* next = b_.CreateAdd(lane0, b_.getInt64(width_));
    lane0->addIncoming(next, b_.GetInsertBlock());
    b_.CreateCondBr(b_.CreateICmpULT(next, n_arg), chunk, exit);
    b_.SetInsertPoint(exit);
    {
        Value* counters = fn_->getArg(5);
        auto* add = block("counters");
        auto* done = block("return");
        b_.CreateCondBr(b_.CreateICmpNE(counters, llvm::ConstantPointerNull::get(llvm::PointerType::get(ctx_, 0))), add,
                        done);
        b_.SetInsertPoint(add);
        // KernelCounters::octaves_skipped is its first field.
        b_.CreateStore(b_.CreateAdd(b_.CreateLoad(i64, counters), b_.CreateLoad(i64, skips_)), counters);
        b_.CreateBr(done);
        b_.SetInsertPoint(done);
    }
    b_.CreateRet(b_.CreateLoad(i64, hits_));
    alloca_b_.CreateBr(entry);
}

LoweredModule lower_program(const ir::Program& p, int width, const std::string& symbol, const std::string& cpu,
                            const std::string& features) {
    LoweredModule out;
    out.context = std::make_unique<llvm::LLVMContext>();
    llvm::LLVMContext& ctx = *out.context;
    out.module = std::make_unique<llvm::Module>(symbol, ctx);
    llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
    auto* fty = llvm::FunctionType::get(llvm::Type::getInt64Ty(ctx),
                                        {ptr, ptr, ptr, llvm::Type::getInt64Ty(ctx), ptr, ptr}, false);
    auto* fn = llvm::Function::Create(fty, llvm::Function::ExternalLinkage, symbol, *out.module);
    fn->addFnAttr("target-cpu", cpu);
    fn->addFnAttr("target-features", features);
    const std::string bits = std::to_string(32 * width);
    fn->addFnAttr("prefer-vector-width", bits);
    fn->addFnAttr("min-legal-vector-width", bits);
    fn->setDoesNotThrow();
    for (int a : {0, 2, 4}) fn->addParamAttr(a, llvm::Attribute::ReadOnly);
    for (int a : {0, 1, 2, 4, 5}) fn->addParamAttr(a, llvm::Attribute::NoCapture);
    Lowering(p, width, *out.module, fn).run();
    return out;
}

}  // namespace smash::jit
