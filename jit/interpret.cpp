// Preparing a program for the interpreted tier: what it can run, the registers of every value
// (shared where the JIT's lowering shares LLVM values), the control-flow jumps, and which outputs
// keep their bits. The passes themselves are interpret_eval.hpp's, once per instruction set.
#include "interpret.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

#include "host.hpp"
#include "lowering_rules.hpp"
#include "smash/error.hpp"

namespace smash::jit {

using interp::Instr;
using ir::Op;

namespace {

// The copy that runs `width` lanes as the JIT's kernels of that width do, if any.
std::optional<interp::Isa> isa_for(int width, std::string* why) {
    const HostCpu& h = host_cpu_info();
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
    if (width == 16 && h.avx512f) return interp::Isa::V4;
    if (width == 8 && h.avx2_fma) return interp::Isa::V3;
#endif
    if (width == 4 && h.sse41) return interp::Isa::Base;
    *why = "no interpreter copy runs " + std::to_string(width) + "-lane kernels' arithmetic on this CPU";
    return std::nullopt;
}

// The value and component that component c of v forwards to: swizzles and constructs pass
// components through unchanged (the lowering reuses the operands' LLVM values).
std::pair<ir::ValueId, int> forwarded(const ir::Program& p, ir::ValueId v, int c) {
    for (;;) {
        const ir::Inst& i = p.insts[v];
        if (i.op == Op::Swizzle) {
            c = i.swz[c], v = i.args[0];
        } else if (i.op == Op::Construct) {
            int a = 0;
            while (c >= p.insts[i.args[a]].type.width) c -= p.insts[i.args[a++]].type.width;
            v = i.args[a];
        } else {
            return {v, c};
        }
    }
}

// The value a component has when the JIT's IRBuilder sees a constant there: constants, and
// swizzles, constructs and negations of constants (which the builder folds).
std::optional<float> constant_component(const ir::Program& p, ir::ValueId v, int c) {
    std::tie(v, c) = forwarded(p, v, c);
    const ir::Inst& i = p.insts[v];
    if (i.op == Op::Const && i.type.is_float()) return i.imm[c];
    if (i.op != Op::Neg) return std::nullopt;
    std::optional<float> x = constant_component(p, i.args[0], c);
    if (x) *x = -*x;
    return x;
}

// Whether component c of v holds bits the kernel passed through unchanged (Lowering::bits_kept):
// constants, input words, uniforms, and selects, negations and absolute values of such.
bool bits_kept(const ir::Program& p, ir::ValueId v, int c) {
    std::tie(v, c) = forwarded(p, v, c);
    const ir::Inst& i = p.insts[v];
    switch (i.op) {
    case Op::Const:
    case Op::Uniform: return true;
    case Op::Input: return !i.packed;
    case Op::Select: return bits_kept(p, i.args[1], c) && bits_kept(p, i.args[2], c);
    case Op::Neg:
    case Op::Abs: return bits_kept(p, i.args[0], c);
    default: return false;
    }
}

// The values an instruction reads (a fused cosine reads the normalizes' operands).
std::vector<ir::ValueId> operands(const ir::Program& p, const ir::Inst& i) {
    if (fused_cosine(p, i)) return {p.insts[i.args[0]].args[0], p.insts[i.args[1]].args[0]};
    return std::vector<ir::ValueId>(i.args.begin(), i.args.begin() + i.nargs);
}

bool has_effect(Op op) { return op == Op::Output || op == Op::Store || ir::op_is_control(op); }

// The ops interpret_eval.hpp runs: an op added to the IR stays compiled until it is added here
// and there.
bool interpreted_op(Op op) {
    switch (op) {
    case Op::Noise:
    case Op::NoiseGrad:
    case Op::Octave:
    case Op::OctaveGrad:
    case Op::Const:
    case Op::Input:
    case Op::Uniform:
    case Op::Construct:
    case Op::Swizzle:
    case Op::Neg:
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Abs:
    case Op::Floor:
    case Op::Frac:
    case Op::Min:
    case Op::Max:
    case Op::Clamp:
    case Op::Lerp:
    case Op::Sqrt:
    case Op::Rsqrt:
    case Op::Exp:
    case Op::Exp2:
    case Op::Log:
    case Op::Log2:
    case Op::Sin:
    case Op::Cos:
    case Op::Tan:
    case Op::Pow:
    case Op::Dot:
    case Op::Cross:
    case Op::Length:
    case Op::Normalize:
    case Op::DerivX:
    case Op::DerivY:
    case Op::Lod:
    case Op::Sample:
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge:
    case Op::Eq:
    case Op::Ne:
    case Op::And:
    case Op::Or:
    case Op::Not:
    case Op::Select:
    case Op::Output:
    case Op::Load:
    case Op::Store:
    case Op::If:
    case Op::Else:
    case Op::EndIf:
    case Op::Loop:
    case Op::Break:
    case Op::Continue:
    case Op::Latch:
    case Op::EndLoop: return true;
    }
    return false;
}

}  // namespace

bool interpreted_width(int width) {
    std::string why;
    return isa_for(width, &why).has_value();
}

std::shared_ptr<const Interpreted> prepare_interpreted(const ir::Program& p, int width, std::string* why) {
    if (p.tier != ir::Tier::Accurate) {
        *why = "the fast tier's functions differ per width; only the accurate tier is interpreted";
        return nullptr;
    }
    const std::optional<interp::Isa> isa = isa_for(width, why);
    if (!isa) return nullptr;
    const size_t n = p.insts.size();
    // Control markers: their partners, and each instruction's depth.
    std::vector<int32_t> partner(n, -1);
    std::vector<int> depth(n, 0);
    {
        std::vector<size_t> open;
        for (size_t v = 0; v < n; ++v) {
            const Op op = p.insts[v].op;
            depth[v] = int(open.size());
            if (op == Op::If || op == Op::Loop) open.push_back(v);
            else if (op == Op::Else) partner[open.back()] = int32_t(v);
            else if (op == Op::EndIf || op == Op::EndLoop) {
                const size_t start = open.back();
                open.pop_back();
                if (op == Op::EndIf) {
                    if (partner[start] >= 0) partner[size_t(partner[start])] = int32_t(v);  // the Else's EndIf
                    else partner[start] = int32_t(v);
                } else {
                    partner[start] = int32_t(v);
                    partner[v] = int32_t(start);
                }
                depth[v] = int(open.size());
            }
        }
    }
    for (size_t v = 0; v < n; ++v) {
        const Op op = p.insts[v].op;
        if (!interpreted_op(op)) {
            *why = "op " + std::to_string(int(op)) + " (of the op table) is not interpreted";
            return nullptr;
        }
        if (op == Op::Output && depth[v] > 0) {
            *why = "an output written under control flow";
            return nullptr;
        }
    }
    // Which values are needed (the fused cosine leaves its normalizes to nobody), and the last
    // instruction that reads each, held to the end of every loop that reads it from outside.
    std::vector<bool> needed(n, false);
    for (size_t v = n; v-- > 0;) {
        const ir::Inst& i = p.insts[v];
        if (!needed[v] && !has_effect(i.op)) continue;
        needed[v] = true;
        for (ir::ValueId a : operands(p, i)) needed[a] = true;
    }
    std::vector<int64_t> last_use(n, -1);
    {
        std::vector<size_t> loops;  // open Loop markers
        for (size_t v = 0; v < n; ++v) {
            const ir::Inst& i = p.insts[v];
            if (i.op == Op::EndLoop) loops.pop_back();
            if (needed[v])
                for (ir::ValueId a : operands(p, i)) {
                    int64_t end = int64_t(v);
                    for (size_t l : loops)
                        if (a < l) end = std::max<int64_t>(end, partner[l]);
                    last_use[a] = std::max(last_use[a], end);
                }
            if (i.op == Op::Loop) loops.push_back(v);
        }
    }

    auto k = std::make_shared<Interpreted>();
    k->isa = *isa;
    k->width = width;
    k->textures = p.textures;
    k->loop_limit = p.loop_limit;
    // As MathLowering decides: mul_add fuses where the CPU has FMA; 4 lanes call SLEEF's avx2128
    // build where it has AVX2 and FMA, sse4 elsewhere (8 and 16 lanes have one build each).
    const HostCpu& host = host_cpu_info();
    k->fma = host.fma;
    k->sleef_build = width == 4 && !host.avx2_fma ? 1 : 0;
    // Registers: permanent ones (constants, uniforms, input words, variables, output staging) and
    // a free list for the rest, each freed after the last instruction that reads it.
    std::vector<int64_t> reg_end;
    std::vector<bool> permanent;
    std::vector<int32_t> free_regs;
    auto fresh = [&](bool keep) {
        reg_end.push_back(-1), permanent.push_back(keep);
        return int32_t(k->registers++);
    };
    auto allocate = [&](int64_t end) {
        int32_t r;
        if (!free_regs.empty()) r = free_regs.back(), free_regs.pop_back();
        else r = fresh(false);
        reg_end[size_t(r)] = end;
        return r;
    };
    std::map<uint32_t, int32_t> const_regs, uniform_regs, input_regs, output_regs;
    auto constant_reg = [&](float value) {
        uint32_t bits;
        std::memcpy(&bits, &value, 4);
        auto [it, added] = const_regs.emplace(bits, 0);
        if (added) it->second = fresh(true), k->constants.emplace_back(it->second, value);
        return it->second;
    };
    auto word_reg = [&](std::map<uint32_t, int32_t>& regs, std::vector<std::pair<int32_t, int32_t>>& list, int word) {
        auto [it, added] = regs.emplace(uint32_t(word), 0);
        if (added) it->second = fresh(true), list.emplace_back(it->second, word);
        return it->second;
    };
    std::vector<std::vector<int32_t>> var_regs;
    for (const ir::Type& t : p.vars) {
        std::vector<int32_t> r;
        for (int c = 0; c < t.width; ++c) r.push_back(fresh(true)), k->variables.push_back(r.back());
        var_regs.push_back(r);
    }
    std::vector<std::array<int32_t, 4>> comps(n, {-1, -1, -1, -1});
    // Instruction index -> its step, for the jumps.
    std::vector<int32_t> step_of(n, -1);
    for (size_t v = 0; v < n; ++v) {
        const ir::Inst& i = p.insts[v];
        if (!needed[v]) continue;
        k->derivatives = k->derivatives || i.op == Op::DerivX || i.op == Op::DerivY;
        std::array<int32_t, 4>& r = comps[v];
        const std::vector<ir::ValueId> args = operands(p, i);
        Instr s;
        s.op = i.op;
        s.width = i.type.width;
        s.arg_width = args.empty() ? 0 : p.insts[args[0]].type.width;
        for (size_t a = 0; a < args.size() && a < 3; ++a)
            for (int c = 0; c < 4; ++c) s.src[a][c] = comps[args[a]][c];
        bool emit = true;
        switch (i.op) {
        case Op::Const:
            for (int c = 0; c < i.type.width; ++c) {
                // A bool constant is all ones or zero in every lane.
                float value = i.imm[c];
                if (i.type.is_bool()) {
                    const uint32_t bits = i.imm[c] != 0 ? 0xffffffffu : 0;
                    std::memcpy(&value, &bits, 4);
                }
                r[c] = constant_reg(value);
            }
            emit = false;
            break;
        case Op::Uniform:
            for (int c = 0; c < i.type.width; ++c) r[c] = word_reg(uniform_regs, k->uniforms, i.slot + c);
            emit = false;
            break;
        case Op::Input:
            if (!i.packed) {
                for (int c = 0; c < i.type.width; ++c) r[c] = word_reg(input_regs, k->inputs, i.slot + c);
                emit = false;
            } else {
                s.src[0][0] = word_reg(input_regs, k->inputs, i.slot);
                s.packed = true;
            }
            break;
        case Op::Swizzle:
            for (int c = 0; c < i.type.width; ++c) r[c] = comps[i.args[0]][i.swz[c]];
            emit = false;
            break;
        case Op::Construct: {
            int c = 0;
            for (int a = 0; a < i.nargs; ++a)
                for (int j = 0; j < p.insts[i.args[a]].type.width; ++j) r[c++] = comps[i.args[a]][j];
            emit = false;
            break;
        }
        case Op::Output:
            s.packed = i.packed;
            s.width = uint8_t(s.arg_width);
            for (int c = 0; c < (i.packed ? 1 : s.arg_width); ++c)
                s.dst[c] = word_reg(output_regs, k->outputs, i.slot + c);
            for (int c = 0; c < s.arg_width; ++c)
                if (!i.packed && bits_kept(p, i.args[0], c)) s.kept |= uint8_t(1u << c);
            break;
        case Op::Load:
            s.slot = i.slot;
            for (int c = 0; c < i.type.width; ++c) s.src[0][c] = var_regs[size_t(i.slot)][size_t(c)];
            break;
        case Op::Store:
            s.slot = i.slot;
            s.width = uint8_t(s.arg_width);
            for (int c = 0; c < s.arg_width; ++c) s.dst[c] = var_regs[size_t(i.slot)][size_t(c)];
            break;
        case Op::Dot: s.cosine = fused_cosine(p, i); break;
        case Op::Lod:
        case Op::Sample: s.slot = i.slot; break;
        case Op::Octave:
        case Op::OctaveGrad:
            for (int c = 0; c < 3; ++c) s.imm[c] = i.imm[c];
            break;
        case Op::Pow:
            for (int c = 0; c < i.type.width; ++c) {
                const std::optional<float> e = constant_component(p, i.args[1], c);
                if (e && integer_exponent(*e)) {
                    s.int_pow |= uint8_t(1u << c);
                    s.exponent[c] = int32_t(*e);
                }
            }
            break;
        default: break;
        }
        // Aliases hold their registers as long as they are read.
        if (!emit) {
            for (int c = 0; c < i.type.width; ++c)
                if (r[c] >= 0 && !permanent[size_t(r[c])])
                    reg_end[size_t(r[c])] = std::max(reg_end[size_t(r[c])], last_use[v]);
        } else if (!i.type.is_void() && i.op != Op::Store && !ir::op_is_control(i.op)) {
            for (int c = 0; c < i.type.width; ++c) r[c] = allocate(last_use[v]);
            for (int c = 0; c < 4; ++c) s.dst[c] = r[c];
        }
        if (ir::op_is_control(i.op)) {
            if (i.nargs) s.src[0][0] = comps[i.args[0]][0];
            s.width = 0;
        }
        if (emit) {
            step_of[v] = int32_t(k->code.size());
            k->code.push_back(s);
        }
        // Registers whose last reader this was go back to the free list (after the result took
        // its own, so that no step writes a register it reads).
        for (ir::ValueId a : args)
            for (int c = 0; c < 4; ++c) {
                const int32_t reg = comps[a][c];
                if (reg >= 0 && !permanent[size_t(reg)] && reg_end[size_t(reg)] <= int64_t(v) &&
                    std::find(free_regs.begin(), free_regs.end(), reg) == free_regs.end()) {
                    free_regs.push_back(reg);
                    reg_end[size_t(reg)] = INT64_MAX;  // freed once
                }
            }
    }
    for (size_t v = 0; v < n; ++v)
        if (step_of[v] >= 0 && partner[v] >= 0) k->code[size_t(step_of[v])].jump = step_of[size_t(partner[v])];
    for (int d : depth) k->max_depth = std::max(k->max_depth, d + 1);
    return k;
}

uint64_t run_interpreted(const Interpreted& k, const float* const* in, float* const* out, const float* uniforms,
                         uint64_t n, const uint32_t* mask, KernelCounters* counters) {
    switch (k.isa) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
    case interp::Isa::V4: return interp::v4::run(k, in, out, uniforms, n, mask, counters);
    case interp::Isa::V3: return interp::v3::run(k, in, out, uniforms, n, mask, counters);
#else
    case interp::Isa::V4:
    case interp::Isa::V3: break;
#endif
    case interp::Isa::Base: return interp::base::run(k, in, out, uniforms, n, mask, counters);
    }
    SMASH_ASSERT(false, "an interpreter copy this build lacks");
}

}  // namespace smash::jit
