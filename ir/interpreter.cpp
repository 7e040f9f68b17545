#include "smash/ir/interpreter.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "eval.hpp"
#include "smash/error.hpp"
#include "smash/ir/texture.hpp"

namespace smash::ir {

namespace {

constexpr double nan_d = std::numeric_limits<double>::quiet_NaN();

// IEEE 754-2019 minimumNumber / maximumNumber: NaN loses, -0 < +0.
double min_number(double a, double b) {
    if (std::isnan(a)) return b;
    if (std::isnan(b)) return a;
    if (a == b) return std::signbit(a) ? a : b;
    return a < b ? a : b;
}

double max_number(double a, double b) {
    if (std::isnan(a)) return b;
    if (std::isnan(b)) return a;
    if (a == b) return std::signbit(a) ? b : a;
    return a > b ? a : b;
}

float word_to_float(uint32_t w) {
    float f;
    std::memcpy(&f, &w, 4);
    return f;
}

uint32_t float_to_word(float f) {
    uint32_t w;
    std::memcpy(&w, &f, 4);
    return w;
}

// Packed output rule: round to nearest (ties to even), clamp to 0..65535, NaN -> 0.
double pack_u16(double x) {
    if (!(x > 0)) return 0;
    if (x >= 65535) return 65535;
    return std::nearbyint(x);
}

}  // namespace

double eval_scalar(Op op, double a, double b, double c) {
    switch (op) {
    case Op::Neg: return -a;
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Abs: return std::fabs(a);
    case Op::Floor: return std::floor(a);
    case Op::Frac: return std::isfinite(a) ? std::min(a - std::floor(a), 0x1.fffffep-1) : nan_d;
    case Op::Min: return min_number(a, b);
    case Op::Max: return max_number(a, b);
    case Op::Clamp: return min_number(max_number(a, b), c);
    case Op::Lerp: return a + c * (b - a);
    case Op::Sqrt: return std::sqrt(a);
    case Op::Rsqrt: return 1.0 / std::sqrt(a);
    case Op::Exp: return std::exp(a);
    case Op::Exp2: return std::exp2(a);
    case Op::Log: return std::log(a);
    case Op::Log2: return std::log2(a);
    case Op::Sin: return std::sin(a);
    case Op::Cos: return std::cos(a);
    case Op::Tan: return std::tan(a);
    case Op::Pow: return std::pow(a, b);
    case Op::Lt: return a < b;
    case Op::Le: return a <= b;
    case Op::Gt: return a > b;
    case Op::Ge: return a >= b;
    case Op::Eq: return a == b;
    case Op::Ne: return a != b;
    case Op::And: return (a != 0) && (b != 0);
    case Op::Or: return (a != 0) || (b != 0);
    case Op::Not: return a == 0;
    default: SMASH_ASSERT(false, "eval_scalar on a non-elementwise op");
    }
}

namespace detail {

DValue eval_pure(const Inst& inst, const DValue* const* args, const Type* types) {
    DValue r;
    const int w = inst.type.width;
    switch (inst.op) {
    case Op::Const:
        for (int c = 0; c < w; ++c) r.c[c] = inst.imm[c];
        return r;
    case Op::Construct: {
        int k = 0;
        for (int a = 0; a < inst.nargs; ++a)
            for (int c = 0; c < types[a].width; ++c) r.c[k++] = args[a]->c[c];
        return r;
    }
    case Op::Swizzle:
        for (int c = 0; c < w; ++c) r.c[c] = args[0]->c[inst.swz[c]];
        return r;
    case Op::Select:
        for (int c = 0; c < w; ++c) r.c[c] = args[0]->c[c] != 0 ? args[1]->c[c] : args[2]->c[c];
        return r;
    case Op::DerivX:
    case Op::DerivY: return r;  // one lane has no quad: 0 (Interpreter::run_quad computes real ones)
    case Op::Noise: {
        // Non-finite coordinates read as 0, as kernels do (jit/noise.cpp): passed on, the
        // reference would convert NaN to int (undefined behaviour) and return NaN, where noise
        // promises a value in [-1, 1].
        double x[4] = {0, 0, 0, 0};
        const int n = types[0].width;
        for (int c = 0; c < n; ++c) x[c] = std::isfinite(args[0]->c[c]) ? args[0]->c[c] : 0.0;
        r.c[0] = n == 4 ? reference_noise4(x[0], x[1], x[2], x[3]) : reference_noise(x[0], x[1], x[2]);
        return r;
    }
    case Op::NoiseGrad: {
        double x[4] = {0, 0, 0, 0};
        const int n = types[0].width;
        bool finite[4];
        for (int c = 0; c < n; ++c) finite[c] = std::isfinite(args[0]->c[c]), x[c] = finite[c] ? args[0]->c[c] : 0.0;
        reference_noise_gradient(x, n, r.c);
        for (int c = 0; c < n; ++c)
            if (!finite[c]) r.c[c] = 0;  // a component read as the constant 0
        return r;
    }
    case Op::Octave:
    case Op::OctaveGrad: {
        // The octave in double, its weight from the same formula the kernels use in float.
        const int n = types[0].width;
        const double f = inst.imm[0], m = inst.imm[2], alpha = args[1]->c[0];
        const bool absolute = inst.imm[1] != 0;
        const double w = inst.nargs == 3 ? octave_weight(f * args[2]->c[0]) : 1.0;
        DValue q;
        for (int c = 0; c < n; ++c) q.c[c] = f * args[0]->c[c];
        const DValue* qa[1] = {&q};
        DValue noise_inst_value;
        Inst noise = inst;
        noise.op = inst.op == Op::Octave ? Op::Noise : Op::NoiseGrad;
        noise.nargs = 1;
        noise.type = inst.op == Op::Octave ? Type::f32(1) : types[0];
        if (inst.op == Op::Octave) {
            if (w == 0) {  // not evaluated, as in the kernels
                r.c[0] = alpha * m;
                return r;
            }
            const double v = eval_pure(noise, qa, types).c[0];
            const double g = absolute ? std::fabs(v) : v;
            r.c[0] = inst.nargs == 3 ? alpha * (w * g + (1 - w) * m) : alpha * g;
            return r;
        }
        if (w == 0) return r;
        const DValue grad = eval_pure(noise, qa, types);
        double coef = alpha * w * f;
        if (absolute) {
            noise.op = Op::Noise;
            noise.type = Type::f32(1);
            if (eval_pure(noise, qa, types).c[0] < 0) coef = -coef;
        }
        for (int c = 0; c < n; ++c) r.c[c] = coef * grad.c[c];
        return r;
    }
    case Op::Dot:
        for (int c = 0; c < types[0].width; ++c) r.c[0] += args[0]->c[c] * args[1]->c[c];
        return r;
    case Op::Cross: {
        const double* a = args[0]->c;
        const double* b = args[1]->c;
        r.c[0] = a[1] * b[2] - a[2] * b[1];
        r.c[1] = a[2] * b[0] - a[0] * b[2];
        r.c[2] = a[0] * b[1] - a[1] * b[0];
        return r;
    }
    case Op::Length:
    case Op::Normalize: {
        // Inputs are floats, so the squares neither overflow nor underflow in double.
        double sum = 0;
        for (int c = 0; c < types[0].width; ++c) sum += args[0]->c[c] * args[0]->c[c];
        const double len = std::sqrt(sum);
        if (inst.op == Op::Length) {
            r.c[0] = len;
        } else {
            for (int c = 0; c < w; ++c) r.c[c] = len == 0 ? 0.0 : args[0]->c[c] / len;
        }
        return r;
    }
    default: break;
    }
    const int n = inst.nargs;
    for (int c = 0; c < w; ++c)
        r.c[c] = eval_scalar(inst.op, args[0]->c[c], n > 1 ? args[1]->c[c] : 0.0, n > 2 ? args[2]->c[c] : 0.0);
    return r;
}

}  // namespace detail

}  // namespace smash::ir

namespace smash::ir {

// Jump targets, one per control marker:
//   If -> the instruction after its Else (or its EndIf), Else -> its EndIf,
//   Loop -> its EndLoop, Break -> its loop's EndLoop, Continue -> its loop's Latch,
//   EndLoop -> its Loop.
Interpreter::Interpreter(const Program& p) : p_(p) {
    jump_.assign(p.insts.size(), 0);
    std::vector<uint32_t> ifs, loops, latch_of(p.insts.size(), 0);
    std::vector<std::vector<uint32_t>> pending;  // per open loop: its Breaks and Continues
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
    output_of_word_.assign(p.output_words(), -1);
    for (size_t k = 0; k < p.outputs.size(); ++k) output_of_word_[p.outputs[k].word] = static_cast<int>(k);
    for (const Slot& s : p.outputs) {
        offsets_.push_back(components_);
        components_ += s.width;
    }
}

namespace {

const TextureData& descriptor(const float* uniforms, const TextureBinding& b) {
    const TextureData* t;
    std::memcpy(&t, uniforms + b.offset, sizeof t);
    SMASH_ASSERT(t != nullptr, "a texture descriptor was not loaded");
    return *t;
}

}  // namespace

struct Interpreter::Lane {
    std::vector<detail::DValue> values, vars;
    std::vector<uint32_t> trips;
    uint32_t pc = 0;
    int limit_hits = 0;
    const uint32_t* in = nullptr;
    double* out = nullptr;
};

void Interpreter::start(Lane& lane, const uint32_t* in, double* out) const {
    lane.values.assign(p_.insts.size(), detail::DValue{});
    lane.vars.assign(p_.vars.size(), detail::DValue{});
    lane.trips.assign(p_.insts.size(), 0);
    lane.pc = 0;
    lane.limit_hits = 0;
    lane.in = in;
    lane.out = out;
}

// Runs the lane from lane.pc to the end, or (stop_at_derivative) to the next DerivX/DerivY, which
// it leaves unexecuted.
void Interpreter::step(Lane& lane, const float* uniforms, bool stop_at_derivative) const {
    const detail::DValue* args[4];
    Type types[4];
    const uint32_t count = static_cast<uint32_t>(p_.insts.size());
    auto& values = lane.values;
    for (uint32_t& v = lane.pc; v < count; ++v) {
        const Inst& i = p_.insts[v];
        detail::DValue& r = values[v];
        switch (i.op) {
        case Op::Input:
            if (i.packed) {
                r.c[0] = lane.in[i.slot] & 0xffffu;
                r.c[1] = lane.in[i.slot] >> 16;
            } else {
                for (int c = 0; c < i.type.width; ++c) r.c[c] = word_to_float(lane.in[i.slot + c]);
            }
            break;
        case Op::Uniform:
            for (int c = 0; c < i.type.width; ++c) r.c[c] = uniforms[i.slot + c];
            break;
        case Op::Output: {
            const detail::DValue& x = values[i.args[0]];
            const int k = output_of_word_[i.slot];
            SMASH_ASSERT(k >= 0, "output instruction without a slot");
            for (int c = 0; c < p_.outputs[k].width; ++c)
                lane.out[offsets_[k] + c] = i.packed ? pack_u16(x.c[c]) : x.c[c];
            break;
        }
        case Op::Load: r = lane.vars[i.slot]; break;
        case Op::Store: lane.vars[i.slot] = values[i.args[0]]; break;
        case Op::If:
            if (values[i.args[0]].c[0] == 0) v = jump_[v] - 1;
            break;
        case Op::Else: v = jump_[v] - 1; break;  // the then-part ran: skip the else-part
        case Op::Loop: lane.trips[v] = 0; break;
        case Op::Break:
        case Op::Continue:
            if (values[i.args[0]].c[0] != 0) v = jump_[v] - (i.op == Op::Break ? 0 : 1);
            break;
        case Op::EndLoop: {
            const uint32_t head = jump_[v];
            if (++lane.trips[head] >= p_.loop_limit) {
                ++lane.limit_hits;  // leave the loop with the values it has
                break;
            }
            v = head;  // the loop body starts after the Loop marker
            break;
        }
        case Op::EndIf:
        case Op::Latch: break;
        case Op::Sample: {
            const TextureBinding& b = p_.textures[i.slot];
            double texel[4];
            reference_sample(b, descriptor(uniforms, b), values[i.args[0]].c, values[i.args[1]].c[0], texel);
            for (int c = 0; c < i.type.width; ++c) r.c[c] = texel[c];
            break;
        }
        case Op::Lod: {
            const TextureBinding& b = p_.textures[i.slot];
            r.c[0] = reference_lod(b, descriptor(uniforms, b), values[i.args[0]].c, values[i.args[1]].c);
            break;
        }
        case Op::DerivX:
        case Op::DerivY:
            if (stop_at_derivative) return;
            [[fallthrough]];
        default:
            for (int a = 0; a < i.nargs; ++a) {
                args[a] = &values[i.args[a]];
                types[a] = p_.insts[i.args[a]].type;
            }
            r = detail::eval_pure(i, args, types);
        }
    }
}

double octave_weight(double x) {
    if (!(x > 0.5)) return 1;  // NaN too: an unknown footprint keeps the plain sum
    if (x >= 1) return 0;
    const double s = 2 * x - 1;
    return 1 - s * s * (3 - 2 * s);
}

int Interpreter::run(const uint32_t* in, const float* uniforms, double* out) const {
    // One scratch lane per thread, reused: the interpreter runs per lane and must not allocate.
    thread_local Lane lane;
    start(lane, in, out);
    step(lane, uniforms, false);
    return lane.limit_hits;
}

int Interpreter::run_quad(const uint32_t* const* in, const float* uniforms, double* const* out) const {
    thread_local Lane lanes[4];
    for (int l = 0; l < 4; ++l) start(lanes[l], in[l], out[l]);
    for (;;) {
        for (Lane& l : lanes) step(l, uniforms, true);
        const uint32_t pc = lanes[0].pc;
        if (pc >= p_.insts.size()) break;
        // Derivatives are top-level (verified), so all four lanes stop at the same one.
        for (const Lane& l : lanes) SMASH_ASSERT(l.pc == pc, "quad lanes diverged at a derivative");
        const Inst& i = p_.insts[pc];
        const int partner_bit = i.op == Op::DerivX ? 1 : 2;
        for (int l = 0; l < 4; ++l) {
            const detail::DValue& lo = lanes[l & ~partner_bit].values[i.args[0]];
            const detail::DValue& hi = lanes[l | partner_bit].values[i.args[0]];
            for (int c = 0; c < i.type.width; ++c) lanes[l].values[pc].c[c] = hi.c[c] - lo.c[c];
        }
        for (Lane& l : lanes) ++l.pc;
    }
    int hits = 0;
    for (const Lane& l : lanes) hits += l.limit_hits;
    return hits;
}

int Interpreter::run_packet(const uint32_t* in, const float* uniforms, uint32_t* out) const {
    thread_local std::vector<double> comps;
    comps.resize(components_);
    const int hits = run(in, uniforms, comps.data());
    for (size_t k = 0; k < p_.outputs.size(); ++k) {
        const Slot& s = p_.outputs[k];
        const double* c = comps.data() + offsets_[k];
        if (s.packed) {
            out[s.word] = static_cast<uint32_t>(c[0]) | (static_cast<uint32_t>(c[1]) << 16);
        } else {
            for (int i = 0; i < s.width; ++i) out[s.word + i] = float_to_word(static_cast<float>(c[i]));
        }
    }
    return hits;
}

}  // namespace smash::ir
