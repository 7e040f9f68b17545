#include "lower.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <set>

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/IntrinsicInst.h>
#include <llvm/IR/Intrinsics.h>

#include "math.hpp"
#include "texture.hpp"
#include "smash/error.hpp"

namespace smash::jit {

using ir::Op;
using llvm::Value;

namespace {

// One IR value in SoA form: a <W x float> (or <W x i1>) per component.
using Components = std::array<Value*, 4>;

// The kernel is one loop over chunks of W lanes. Per chunk: masked loads of every input word
// (the tail mask keeps reads inside [0, n)), the program's body on component vectors, and masked
// stores under tail & active masks. All loads precede all stores, so in-place use (out[k] ==
// in[k]) is safe without alias analysis.
//
// Control flow runs on masks. `exec_` holds the lanes executing the current instruction. An if
// runs its then-part only when some executing lane takes it (and likewise its else-part), so a
// side no lane takes costs one mask test. A loop repeats while any lane is still in it; break and
// continue remove lanes from `alive` / add them to `cont`, and a lane that has left keeps its
// variables. Variables live in allocas, written with select(exec, new, old); LLVM's mem2reg turns
// them back into SSA.
class Lowering {
public:
    Lowering(const ir::Program& p, int width, llvm::Module& m, llvm::Function* fn)
        : p_(p), width_(width), ctx_(m.getContext()), b_(ctx_), alloca_b_(ctx_), math_(b_, m, width, p.tier),
          tex_(b_, m, math_, width, p.tier), fn_(fn), vals_(p.insts.size()) {
        vbool_ = llvm::FixedVectorType::get(b_.getInt1Ty(), width);
    }

    void run();

private:
    struct Frame {
        Op kind;             // If or Loop
        Value* entry_exec;   // lanes executing when the region was entered
        Value* cond = nullptr;
        llvm::BasicBlock* else_check = nullptr;  // If: tests whether any lane takes the else-part
        llvm::BasicBlock* merge = nullptr;       // If: after endif; Loop: the exit
        llvm::BasicBlock* header = nullptr;      // Loop
        llvm::AllocaInst* alive = nullptr;       // Loop: lanes still in the loop
        llvm::AllocaInst* cont = nullptr;        // Loop: lanes that continued this iteration
        llvm::AllocaInst* trips = nullptr;       // Loop: iterations since entry
        bool has_else = false;
    };

    llvm::AllocaInst* entry_alloca(llvm::Type* t, const char* name) { return alloca_b_.CreateAlloca(t, nullptr, name); }
    llvm::BasicBlock* block(const char* name) { return llvm::BasicBlock::Create(ctx_, name, fn_); }
    Value* any(Value* mask) { return b_.CreateOrReduce(mask); }
    Value* all_true() { return llvm::ConstantInt::getTrue(vbool_); }
    // Lanes of the innermost loop that may still run this iteration.
    Value* loop_active() {
        for (auto it = frames_.rbegin(); it != frames_.rend(); ++it)
            if (it->kind == Op::Loop)
                return b_.CreateAnd(b_.CreateLoad(vbool_, it->alive), b_.CreateNot(b_.CreateLoad(vbool_, it->cont)));
        return all_true();
    }
    Frame& innermost_loop() {
        for (auto it = frames_.rbegin(); it != frames_.rend(); ++it)
            if (it->kind == Op::Loop) return *it;
        SMASH_ASSERT(false, "break/continue outside a loop passed the verifier");
    }

    void lower_control(const ir::Inst& i);
    void lower_value(size_t v);
    void lower_octave(size_t v);
    Value* output_value(Value* v);
    bool bits_kept(Value* v) const;

    const ir::Program& p_;
    int width_;
    llvm::LLVMContext& ctx_;
    llvm::IRBuilder<> b_, alloca_b_;
    MathLowering math_;
    TextureLowering tex_;
    llvm::Function* fn_;
    llvm::VectorType* vbool_;
    std::vector<Components> vals_;
    std::vector<std::array<llvm::AllocaInst*, 4>> vars_;
    std::vector<Frame> frames_;
    std::map<int, Value*> loaded_, out_ptr_;
    std::vector<std::pair<int, Value*>> stores_;
    std::set<Value*> passed_through_;  // input words and uniforms as loaded: their bits are kept
    Value* exec_ = nullptr;
    Value* active_ = nullptr;  // lanes in range whose mask bit is set: the ones counted and stored
    llvm::AllocaInst* hits_ = nullptr;
    llvm::AllocaInst* skips_ = nullptr;  // KernelCounters::octaves_skipped of this call
    std::vector<size_t> octave_grad_of_;  // Octave -> the OctaveGrad lowered with it (or none)
    std::vector<bool> lowered_early_;     // OctaveGrads lowered with their Octave
};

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
        for (int c = 0; c < t.width; ++c) a[c] = entry_alloca(t.is_bool() ? static_cast<llvm::Type*>(vbool_) : vf, "var");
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
        b_.CreateCondBr(b_.CreateICmpNE(counters, llvm::ConstantPointerNull::get(llvm::PointerType::get(ctx_, 0))), add, done);
        b_.SetInsertPoint(add);
        // KernelCounters::octaves_skipped is its first field.
        b_.CreateStore(b_.CreateAdd(b_.CreateLoad(i64, counters), b_.CreateLoad(i64, skips_)), counters);
        b_.CreateBr(done);
        b_.SetInsertPoint(done);
    }
    b_.CreateRet(b_.CreateLoad(i64, hits_));
    alloca_b_.CreateBr(entry);
}

void Lowering::lower_control(const ir::Inst& i) {
    switch (i.op) {
    case Op::If: {
        Frame f{Op::If, exec_};
        f.cond = vals_[i.args[0]][0];
        f.else_check = block("else.check");
        f.merge = block("endif");
        auto* then_bb = block("then");
        Value* then_mask = b_.CreateAnd(exec_, f.cond);
        b_.CreateCondBr(any(then_mask), then_bb, f.else_check);
        b_.SetInsertPoint(then_bb);
        exec_ = then_mask;
        frames_.push_back(f);
        break;
    }
    case Op::Else: {
        Frame& f = frames_.back();
        b_.CreateBr(f.else_check);
        b_.SetInsertPoint(f.else_check);
        auto* else_bb = block("else");
        Value* else_mask = b_.CreateAnd(b_.CreateAnd(f.entry_exec, b_.CreateNot(f.cond)), loop_active());
        b_.CreateCondBr(any(else_mask), else_bb, f.merge);
        b_.SetInsertPoint(else_bb);
        exec_ = else_mask;
        f.has_else = true;
        break;
    }
    case Op::EndIf: {
        Frame f = frames_.back();
        frames_.pop_back();
        b_.CreateBr(f.merge);
        if (!f.has_else) {
            b_.SetInsertPoint(f.else_check);
            b_.CreateBr(f.merge);
        }
        b_.SetInsertPoint(f.merge);
        exec_ = b_.CreateAnd(f.entry_exec, loop_active());
        break;
    }
    case Op::Loop: {
        Frame f{Op::Loop, exec_};
        f.alive = entry_alloca(vbool_, "alive");
        f.cont = entry_alloca(vbool_, "cont");
        f.trips = entry_alloca(b_.getInt32Ty(), "trips");
        b_.CreateStore(exec_, f.alive);
        b_.CreateStore(b_.getInt32(0), f.trips);
        f.header = block("loop");
        f.merge = block("endloop");
        auto* body = block("body");
        b_.CreateBr(f.header);
        b_.SetInsertPoint(f.header);
        b_.CreateStore(llvm::ConstantInt::getFalse(vbool_), f.cont);
        Value* alive = b_.CreateLoad(vbool_, f.alive);
        b_.CreateCondBr(any(alive), body, f.merge);
        b_.SetInsertPoint(body);
        exec_ = alive;
        frames_.push_back(f);
        break;
    }
    case Op::Break: {
        Frame& f = innermost_loop();
        Value* leaving = b_.CreateAnd(exec_, vals_[i.args[0]][0]);
        b_.CreateStore(b_.CreateAnd(b_.CreateLoad(vbool_, f.alive), b_.CreateNot(leaving)), f.alive);
        exec_ = b_.CreateAnd(exec_, b_.CreateNot(leaving));
        break;
    }
    case Op::Continue: {
        Frame& f = innermost_loop();
        Value* skipping = b_.CreateAnd(exec_, vals_[i.args[0]][0]);
        b_.CreateStore(b_.CreateOr(b_.CreateLoad(vbool_, f.cont), skipping), f.cont);
        exec_ = b_.CreateAnd(exec_, b_.CreateNot(skipping));
        break;
    }
    case Op::Latch: {
        Frame& f = frames_.back();
        b_.CreateStore(llvm::ConstantInt::getFalse(vbool_), f.cont);
        exec_ = b_.CreateLoad(vbool_, f.alive);
        break;
    }
    case Op::EndLoop: {
        Frame f = frames_.back();
        frames_.pop_back();
        // The iteration limit: after loop_limit iterations the lanes still in the loop leave it
        // and are counted, so a runaway loop is reported instead of hanging.
        Value* trips = b_.CreateAdd(b_.CreateLoad(b_.getInt32Ty(), f.trips), b_.getInt32(1));
        b_.CreateStore(trips, f.trips);
        auto* over = block("loop.limit");
        b_.CreateCondBr(b_.CreateICmpUGE(trips, b_.getInt32(p_.loop_limit)), over, f.header);
        b_.SetInsertPoint(over);
        // Helper lanes (see run) are not counted.
        Value* stuck = b_.CreateBitCast(b_.CreateAnd(b_.CreateLoad(vbool_, f.alive), active_), b_.getIntNTy(width_));
        Value* count = b_.CreateZExt(b_.CreateUnaryIntrinsic(llvm::Intrinsic::ctpop, stuck), b_.getInt64Ty());
        b_.CreateStore(b_.CreateAdd(b_.CreateLoad(b_.getInt64Ty(), hits_), count), hits_);
        b_.CreateBr(f.merge);
        b_.SetInsertPoint(f.merge);
        exec_ = b_.CreateAnd(f.entry_exec, loop_active());
        break;
    }
    default:
        SMASH_ASSERT(false, "not a control marker");
    }
}

// Whether v's bits are those of inputs, uniforms or constants, chosen (select) or with the sign
// set or cleared (neg, abs): the same at every width, NaN payloads included.
bool Lowering::bits_kept(Value* v) const {
    if (llvm::isa<llvm::Constant>(v) || passed_through_.count(v)) return true;
    if (auto* s = llvm::dyn_cast<llvm::SelectInst>(v)) return bits_kept(s->getTrueValue()) && bits_kept(s->getFalseValue());
    if (auto* u = llvm::dyn_cast<llvm::UnaryOperator>(v)) return u->getOpcode() == llvm::Instruction::FNeg && bits_kept(u->getOperand(0));
    if (auto* c = llvm::dyn_cast<llvm::IntrinsicInst>(v)) return c->getIntrinsicID() == llvm::Intrinsic::fabs && bits_kept(c->getArgOperand(0));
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
    case Op::Const:
        break;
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
        const ir::Inst& a = p_.insts[i.args[0]];
        const ir::Inst& b = p_.insts[i.args[1]];
        if (a.op == Op::Normalize && b.op == Op::Normalize && p_.tier == ir::Tier::Accurate) {
            r[0] = math_.cosine(vals_[a.args[0]].data(), vals_[b.args[0]].data(), arg_width(0));
            break;
        }
        r[0] = math_.dot(arg(0).data(), arg(1).data(), arg_width(0));
        break;
    }
    case Op::Cross:
        math_.cross(arg(0).data(), arg(1).data(), r.data());
        break;
    case Op::Length:
        r[0] = math_.length(arg(0).data(), arg_width(0));
        break;
    case Op::Normalize:
        math_.normalize(arg(0).data(), arg_width(0), r.data());
        break;
    case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Eq: case Op::Ne:
        for (int c = 0; c < i.type.width; ++c) r[c] = math_.compare(i.op, arg(0)[c], arg(1)[c]);
        break;
    case Op::DerivX:
    case Op::DerivY:
        for (int c = 0; c < i.type.width; ++c) r[c] = tex_.derivative(i.op, arg(0)[c]);
        break;
    case Op::Lod:
        r[0] = tex_.lod(p_.textures[i.slot], fn_->getArg(2), arg(0).data(), arg(1).data(), arg_width(0));
        break;
    case Op::Sample:
        tex_.sample(p_.textures[i.slot], fn_->getArg(2), arg(0).data(), arg(1)[0], r.data());
        break;
    case Op::Noise:
        r[0] = tex_.noise(arg(0).data(), arg_width(0));
        break;
    case Op::NoiseGrad:
        tex_.noise_gradient(arg(0).data(), arg_width(0), r.data());
        break;
    case Op::Octave:
    case Op::OctaveGrad:
        if (!lowered_early_[v]) lower_octave(v);
        break;
    default:
        SMASH_ASSERT(ir::op_is_elementwise(i.op), "unlowered op");
        for (int c = 0; c < i.type.width; ++c)
            r[c] = math_.elementwise(i.op, arg(0)[c], i.nargs > 1 ? arg(1)[c] : nullptr, i.nargs > 2 ? arg(2)[c] : nullptr);
    }
}

// Op::Octave (and the OctaveGrad paired with it, or an OctaveGrad alone). Plain (no footprint):
// the ops the expanded form runs, in its order (mul, noise, abs, mul), so the bits are the same.
// Band limited: the weight per lane, then the noise in a block of its own that a step enters only
// when some executing lane keeps part of the octave; a step that skips it counts its lanes. A lane
// whose weight is 0 gets alpha * m on both paths (0 * g + 1 * m is m exactly), so what a lane
// gets does not depend on its neighbours: frames stay the same at every SIMD width.
void Lowering::lower_octave(size_t v) {
    const ir::Inst& i = p_.insts[v];
    const bool is_grad = i.op == Op::OctaveGrad;
    const size_t grad = is_grad ? v : octave_grad_of_[v];
    const bool want_value = !is_grad, want_grad = grad != SIZE_MAX;
    const int n = p_.insts[i.args[0]].type.width;
    const float f = i.imm[0], m = i.imm[2];
    const bool absolute = i.imm[1] != 0;
    const Components& p = vals_[i.args[0]];
    Value* alpha = vals_[i.args[1]][0];
    Value* one = math_.splat(1.0f);
    Value* zero = math_.splat(0.0f);

    // The octave in the lanes that evaluate it; w null: weight 1 (plain).
    auto evaluate = [&](Value* w, Value* drop, Value*& value, Value** gradient) {
        Value* q[4] = {nullptr, nullptr, nullptr, nullptr};
        for (int c = 0; c < n; ++c) q[c] = f == 1.0f ? p[c] : b_.CreateFMul(p[c], math_.splat(f));
        Value* noise = (want_value || absolute) ? tex_.noise(q, n) : nullptr;
        if (want_value) {
            Value* g = absolute ? math_.elementwise(Op::Abs, noise, nullptr, nullptr) : noise;
            value = w ? b_.CreateFMul(alpha, b_.CreateFAdd(b_.CreateFMul(w, g),
                                                           b_.CreateFMul(b_.CreateFSub(one, w), math_.splat(m))))
                      : b_.CreateFMul(alpha, g);
        }
        if (want_grad) {
            Value* g[4] = {nullptr, nullptr, nullptr, nullptr};
            tex_.noise_gradient(q, n, g);
            Value* coef = w ? b_.CreateFMul(alpha, w) : alpha;
            if (absolute) coef = b_.CreateSelect(b_.CreateFCmpOLT(noise, zero), b_.CreateFNeg(coef), coef);
            coef = b_.CreateFMul(coef, math_.splat(f));
            for (int c = 0; c < n; ++c) {
                gradient[c] = b_.CreateFMul(coef, g[c]);
                if (drop) gradient[c] = b_.CreateSelect(drop, zero, gradient[c]);
            }
        }
    };

    Value* value = nullptr;
    Value* gradient[4] = {nullptr, nullptr, nullptr, nullptr};
    if (i.nargs == 2) {
        evaluate(nullptr, nullptr, value, gradient);
    } else {
        Value* x = b_.CreateFMul(math_.splat(f), vals_[i.args[2]][0]);
        Value* keep = b_.CreateFCmpULE(x, math_.splat(0.5f));  // also NaN: the plain sum
        Value* drop = b_.CreateFCmpOGE(x, one);
        Value* s = b_.CreateFSub(b_.CreateFMul(math_.splat(2.0f), x), one);
        Value* fade = b_.CreateFSub(one, b_.CreateFMul(b_.CreateFMul(s, s),
                                                       b_.CreateFSub(math_.splat(3.0f), b_.CreateFMul(math_.splat(2.0f), s))));
        Value* w = b_.CreateSelect(keep, one, b_.CreateSelect(drop, zero, fade));
        auto* eval_bb = block("octave");
        auto* skip_bb = block("octave.skip");
        auto* merge = block("octave.done");
        b_.CreateCondBr(any(b_.CreateAnd(exec_, b_.CreateNot(drop))), eval_bb, skip_bb);
        b_.SetInsertPoint(eval_bb);
        Value* eval_value = nullptr;
        Value* eval_gradient[4] = {nullptr, nullptr, nullptr, nullptr};
        evaluate(w, drop, eval_value, eval_gradient);
        llvm::BasicBlock* eval_end = b_.GetInsertBlock();
        b_.CreateBr(merge);
        b_.SetInsertPoint(skip_bb);
        Value* skip_value = want_value ? b_.CreateFMul(alpha, math_.splat(m)) : nullptr;
        if (want_value) {  // an OctaveGrad alone is not counted: its octave was
            Value* lanes = b_.CreateBitCast(b_.CreateAnd(exec_, active_), b_.getIntNTy(width_));
            Value* count = b_.CreateZExt(b_.CreateUnaryIntrinsic(llvm::Intrinsic::ctpop, lanes), b_.getInt64Ty());
            b_.CreateStore(b_.CreateAdd(b_.CreateLoad(b_.getInt64Ty(), skips_), count), skips_);
        }
        b_.CreateBr(merge);
        b_.SetInsertPoint(merge);
        auto phi = [&](Value* a, Value* b) {
            llvm::PHINode* ph = b_.CreatePHI(a->getType(), 2);
            ph->addIncoming(a, eval_end);
            ph->addIncoming(b, skip_bb);
            return ph;
        };
        if (want_value) value = phi(eval_value, skip_value);
        if (want_grad)
            for (int c = 0; c < n; ++c) gradient[c] = phi(eval_gradient[c], zero);
    }
    if (want_value) vals_[v][0] = value;
    if (want_grad)
        for (int c = 0; c < n; ++c) vals_[grad][c] = gradient[c];
}

}  // namespace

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
