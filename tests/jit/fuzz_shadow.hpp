// The fuzzer's shadow run: a Program evaluated per lane (or 2x2 quad) like the interpreter, on the
// value-and-bound pairs of fuzz_bounds.hpp, noting the lanes whose control decisions are uncertain.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include "fuzz_bounds.hpp"
#include "smash/ir/program.hpp"

namespace smash::fuzz {

// The shadow run: the interpreter's control flow (same jump table), on Approx tuples.
class BoundEvaluator {
public:
    struct Lane {
        std::vector<Tuple> values, vars;
        std::vector<uint32_t> trips;
        uint32_t pc = 0;
        int limit_hits = 0;
        bool tainted = false;   // an if/break/continue decided on an uncertain bool
        bool phantom = false;   // a quad slot with no kernel lane (beyond n): derivatives with it are Unknown
        uint32_t taint_pc = 0;  // the first uncertain decision
        const uint32_t* in = nullptr;
        std::vector<Approx> out;  // output components in Interpreter order
    };

    explicit BoundEvaluator(const ir::Program& p) : p_(p) {
        jump_.assign(p.insts.size(), 0);
        std::vector<uint32_t> ifs, loops, latch_of(p.insts.size(), 0);
        std::vector<std::vector<uint32_t>> pending;
        for (uint32_t v = 0; v < p.insts.size(); ++v) {
            switch (p.insts[v].op) {
            case Op::If: ifs.push_back(v); break;
            case Op::Else:
                jump_[ifs.back()] = v + 1;
                ifs.back() = v;
                break;
            case Op::EndIf:
                jump_[ifs.back()] = v;
                ifs.pop_back();
                break;
            case Op::Loop:
                loops.push_back(v);
                pending.emplace_back();
                break;
            case Op::Break:
            case Op::Continue: pending.back().push_back(v); break;
            case Op::Latch: latch_of[loops.back()] = v; break;
            case Op::EndLoop:
                jump_[loops.back()] = v;
                jump_[v] = loops.back();
                for (uint32_t b : pending.back()) jump_[b] = p.insts[b].op == Op::Break ? v : latch_of[loops.back()];
                loops.pop_back();
                pending.pop_back();
                break;
            default: break;
            }
        }
        for (const ir::Slot& s : p.outputs) {
            offsets_.push_back(components_);
            components_ += s.width;
        }
        output_of_word_.assign(p.output_words(), -1);
        for (size_t k = 0; k < p.outputs.size(); ++k) output_of_word_[p.outputs[k].word] = static_cast<int>(k);
    }

    int output_components() const { return components_; }
    int component_offset(int output) const { return offsets_[output]; }

    // Runs a 2x2 quad in step, like Interpreter::run_quad. lanes[l].in and .phantom must be set.
    void run_quad(Lane* lanes, const float* uniforms) const {
        for (int l = 0; l < 4; ++l) start(lanes[l]);
        for (;;) {
            for (int l = 0; l < 4; ++l) step(lanes[l], uniforms);
            const uint32_t pc = lanes[0].pc;
            if (pc >= p_.insts.size()) break;
            const ir::Inst& i = p_.insts[pc];
            const int partner_bit = i.op == Op::DerivX ? 1 : 2;
            for (int l = 0; l < 4; ++l) {
                const Lane& lo = lanes[l & ~partner_bit];
                const Lane& hi = lanes[l | partner_bit];
                const bool trusted = !lo.tainted && !hi.tainted && !lo.phantom && !hi.phantom;
                for (int c = 0; c < i.type.width; ++c) {
                    const Approx d = binary(Op::Sub, hi.values[i.args[0]][c], lo.values[i.args[0]][c], p_.tier);
                    lanes[l].values[pc][c] = trusted ? d : unknown(d.r);
                }
            }
            for (int l = 0; l < 4; ++l) ++lanes[l].pc;
        }
    }

private:
    void start(Lane& lane) const {
        lane.values.assign(p_.insts.size(), Tuple{});
        lane.vars.assign(p_.vars.size(), Tuple{});
        for (Tuple& t : lane.vars) t.fill(exact(0.0));  // the interpreter starts variables at 0
        lane.trips.assign(p_.insts.size(), 0);
        lane.pc = 0;
        lane.limit_hits = 0;
        lane.tainted = false;
        lane.out.assign(components_, Approx{});
    }

    static float word_float(uint32_t w) { return std::bit_cast<float>(w); }

    void decide(Lane& lane, const Approx& cond) const {
        if (cond.unknown() && !lane.tainted) {
            lane.tainted = true;
            lane.taint_pc = lane.pc;
        }
    }

    // Runs to the end or to the next derivative (left unexecuted).
    void step(Lane& lane, const float* uniforms) const {
        const uint32_t count = static_cast<uint32_t>(p_.insts.size());
        const ir::Tier tier = p_.tier;
        for (uint32_t& v = lane.pc; v < count; ++v) {
            const ir::Inst& i = p_.insts[v];
            Tuple& r = lane.values[v];
            auto arg = [&](int a) -> const Tuple& { return lane.values[i.args[a]]; };
            auto arg_width = [&](int a) { return p_.insts[i.args[a]].type.width; };
            const int w = i.type.width;
            switch (i.op) {
            case Op::Const:
                for (int c = 0; c < w; ++c) r[c] = exact(i.imm[c]);
                break;
            case Op::Input:
                if (i.packed) {
                    r[0] = exact(lane.in[i.slot] & 0xffffu);
                    r[1] = exact(lane.in[i.slot] >> 16);
                } else {
                    for (int c = 0; c < w; ++c) r[c] = exact(word_float(lane.in[i.slot + c]));
                }
                break;
            case Op::Uniform:
                for (int c = 0; c < w; ++c) r[c] = exact(uniforms[i.slot + c]);
                break;
            case Op::Construct: {
                int k = 0;
                for (int a = 0; a < i.nargs; ++a)
                    for (int c = 0; c < arg_width(a); ++c) r[k++] = arg(a)[c];
                break;
            }
            case Op::Swizzle:
                for (int c = 0; c < w; ++c) r[c] = arg(0)[i.swz[c]];
                break;
            case Op::Select:
                for (int c = 0; c < w; ++c) r[c] = select(arg(0)[c], arg(1)[c], arg(2)[c], i.type.is_bool());
                break;
            case Op::Clamp:
                for (int c = 0; c < w; ++c) r[c] = clamp(arg(0)[c], arg(1)[c], arg(2)[c], tier);
                break;
            case Op::Lerp:
                for (int c = 0; c < w; ++c) r[c] = lerp(arg(0)[c], arg(1)[c], arg(2)[c], tier);
                break;
            case Op::Dot: r[0] = dot(arg(0), arg(1), arg_width(0), tier, i.args[0] == i.args[1]); break;
            case Op::Cross: r = cross(arg(0), arg(1), tier); break;
            case Op::Length: r[0] = length(arg(0), arg_width(0), tier); break;
            case Op::Normalize: r = normalize(arg(0), arg_width(0), tier); break;
            case Op::Noise: r[0] = noise(arg(0), arg_width(0), tier); break;
            case Op::NoiseGrad: r = noise_gradient(arg(0), arg_width(0)); break;
            case Op::Lt:
            case Op::Le:
            case Op::Gt:
            case Op::Ge:
            case Op::Eq:
            case Op::Ne:
                for (int c = 0; c < w; ++c) r[c] = compare(i.op, arg(0)[c], arg(1)[c]);
                break;
            case Op::And:
            case Op::Or:
                for (int c = 0; c < w; ++c) r[c] = logic(i.op, arg(0)[c], arg(1)[c]);
                break;
            case Op::Not:
                for (int c = 0; c < w; ++c) r[c] = logic(i.op, arg(0)[c], arg(0)[c]);
                break;
            case Op::Output: {
                const int k = output_of_word_[i.slot];
                for (int c = 0; c < p_.outputs[k].width; ++c) lane.out[offsets_[k] + c] = arg(0)[c];
                break;
            }
            case Op::Load: r = lane.vars[i.slot]; break;
            case Op::Store: lane.vars[i.slot] = arg(0); break;
            case Op::If:
                decide(lane, arg(0)[0]);
                if (arg(0)[0].r == 0) v = jump_[v] - 1;
                break;
            case Op::Else: v = jump_[v] - 1; break;
            case Op::Loop: lane.trips[v] = 0; break;
            case Op::Break:
            case Op::Continue:
                decide(lane, arg(0)[0]);
                if (arg(0)[0].r != 0) v = jump_[v] - (i.op == Op::Break ? 0 : 1);
                break;
            case Op::EndLoop: {
                const uint32_t head = jump_[v];
                if (++lane.trips[head] >= p_.loop_limit) {
                    ++lane.limit_hits;
                    break;
                }
                v = head;
                break;
            }
            case Op::EndIf:
            case Op::Latch: break;
            case Op::DerivX:
            case Op::DerivY: return;
            case Op::Sample:
            case Op::Lod:
                for (int c = 0; c < w; ++c) r[c] = unknown(nan_d);  // the fuzzer makes no textures
                break;
            default:
                for (int c = 0; c < w; ++c) {
                    if (i.nargs == 1) r[c] = unary(i.op, arg(0)[c], tier);
                    else r[c] = binary(i.op, arg(0)[c], arg(1)[c], tier, i.args[0] == i.args[1]);
                }
            }
        }
    }

    const ir::Program& p_;
    std::vector<uint32_t> jump_;
    std::vector<int> offsets_, output_of_word_;
    int components_ = 0;
};

}  // namespace smash::fuzz
