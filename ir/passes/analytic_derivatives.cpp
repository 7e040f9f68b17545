#include <map>
#include <utility>

#include "rewrite.hpp"
#include "smash/error.hpp"
#include "smash/ir/passes.hpp"

namespace smash::ir {

namespace {

// Ops whose derivative is written in terms of their operands' derivatives below: those the op
// table flags differentiable (ir/op.hpp), pow only with a constant or uniform exponent. Select
// differentiates its two values, not its condition.
bool differentiable_op(const Program& p, const Inst& i) {
    if (!op_is_differentiable(i.op)) return false;
    switch (i.op) {
    case Op::Pow: {
        ValueId e = i.args[1];
        while (p.insts[e].op == Op::Swizzle) e = p.insts[e].args[0];  // a broadcast exponent
        return i.type.is_float() && (p.insts[e].op == Op::Const || p.insts[e].op == Op::Uniform);
    }
    case Op::Input: return i.type.is_float() && !i.packed;  // packed words are pixel positions, not planes
    case Op::Octave: {  // a constant or uniform weight (the footprint's own change is ignored)
        ValueId a = i.args[1];
        while (p.insts[a].op == Op::Swizzle) a = p.insts[a].args[0];
        return p.insts[a].op == Op::Const || p.insts[a].op == Op::Uniform;
    }
    default: return i.type.is_float();
    }
}

// The operands a derivative goes through: Select's values, not its condition; an octave's point.
int first_differentiated(Op op) { return op == Op::Select ? 1 : 0; }
int last_differentiated(const Inst& i) { return i.op == Op::Octave ? 1 : i.nargs; }

bool differentiable_cone(const Program& p, std::vector<int8_t>& ok, ValueId v) {
    if (ok[v] >= 0) return ok[v] == 1;
    const Inst& i = p.insts[v];
    bool r = differentiable_op(p, i);
    for (int a = first_differentiated(i.op); r && a < last_differentiated(i); ++a)
        r = differentiable_cone(p, ok, i.args[a]);
    ok[v] = r ? 1 : 0;
    return r;
}

// Forward-mode differentiation into a Rewrite: d(v) is emitted just before the derivative that
// needs it, from the already emitted values and the inputs' derivatives.
class Differentiator {
public:
    Differentiator(Program& p, detail::Rewrite& rw, std::vector<ValueId>& new_id) : p_(p), rw_(rw), new_id_(new_id) {}

    ValueId derivative(ValueId v, int axis) {
        const auto key = std::make_pair(v, axis);
        if (auto it = memo_.find(key); it != memo_.end()) return it->second;
        const ValueId d = compute(v, axis);
        memo_.emplace(key, d);
        return d;
    }

private:
    ValueId emit(Op op, Type type, std::initializer_list<ValueId> args) {
        Inst i;
        i.op = op;
        i.type = type;
        i.nargs = uint8_t(args.size());
        int k = 0;
        for (ValueId a : args) i.args[k++] = a;
        return rw_.emit(i);
    }
    ValueId zero(Type t) { return constant(t, 0.0f); }
    ValueId constant(Type t, float v) {
        Inst i;
        i.op = Op::Const;
        i.type = t;
        i.imm = {v, v, v, v};
        return rw_.emit(i);
    }
    // A scalar as n components.
    ValueId broadcast(ValueId s, int n) {
        if (n == 1) return s;
        Inst i;
        i.op = Op::Swizzle;
        i.type = Type::f32(n);
        i.nargs = 1;
        i.args[0] = s;
        i.swz = {0, 0, 0, 0};
        return rw_.emit(i);
    }
    ValueId input_derivative(const Inst& in, int axis) {
        int index = -1;
        for (size_t k = 0; k < p_.inputs.size(); ++k)
            if (p_.inputs[k].word == in.slot && p_.inputs[k].derivative_of < 0) index = int(k);
        const auto key = std::make_pair(index, axis);
        auto it = input_slots_.find(key);
        if (it == input_slots_.end()) {
            Slot s = p_.inputs[size_t(index)];
            s.name = std::string(axis ? "ddy." : "ddx.") + s.name;
            s.word = p_.input_words();
            s.derivative_of = index;
            s.derivative_axis = uint8_t(axis);
            p_.inputs.push_back(s);
            it = input_slots_.emplace(key, s.word).first;
        }
        // The input may be read from a later component of the slot (an Input of part of it).
        const int first = p_.inputs[size_t(index)].word;
        Inst i;
        i.op = Op::Input;
        i.type = in.type;
        i.slot = it->second + (in.slot - first);
        return rw_.emit(i);
    }

    ValueId compute(ValueId v, int axis) {
        const Inst& old = p_.insts[v];
        const Type t = old.type;
        const ValueId self = new_id_[v];
        const ValueId a = old.nargs > 0 ? new_id_[old.args[0]] : no_value;
        const ValueId b = old.nargs > 1 ? new_id_[old.args[1]] : no_value;
        auto da = [&] { return derivative(old.args[0], axis); };
        auto db = [&] { return derivative(old.args[1], axis); };
        switch (old.op) {
        case Op::Const:
        case Op::Uniform:
        case Op::Floor: return zero(t);
        case Op::Input: return input_derivative(old, axis);
        case Op::Swizzle: {
            Inst i = rw_.new_inst(self);
            i.args[0] = da();
            return rw_.emit(i);
        }
        case Op::Construct: {
            Inst i = rw_.new_inst(self);
            for (int k = 0; k < old.nargs; ++k) i.args[k] = derivative(old.args[k], axis);
            return rw_.emit(i);
        }
        case Op::Neg: return emit(Op::Neg, t, {da()});
        case Op::Add:
        case Op::Sub: return emit(old.op, t, {da(), db()});
        case Op::Frac:  // x - floor(x): the jumps are where the texture wraps
            return da();
        case Op::Mul: return emit(Op::Add, t, {emit(Op::Mul, t, {da(), b}), emit(Op::Mul, t, {a, db()})});
        case Op::Div:  // d(a/b) = (da - (a/b) db) / b
            return emit(Op::Div, t, {emit(Op::Sub, t, {da(), emit(Op::Mul, t, {self, db()})}), b});
        case Op::Dot: return emit(Op::Add, t, {emit(Op::Dot, t, {da(), b}), emit(Op::Dot, t, {a, db()})});
        case Op::Abs: {
            const ValueId d = da();
            const ValueId negative = emit(Op::Lt, Type::boolean(t.width), {a, zero(t)});
            return emit(Op::Select, t, {negative, emit(Op::Neg, t, {d}), d});
        }
        case Op::Noise: {  // grad noise(a) . da
            const Type pt = rw_.new_inst(a).type;
            const ValueId g = emit(Op::NoiseGrad, pt, {a});
            return emit(pt.width == 1 ? Op::Mul : Op::Dot, t, {g, da()});
        }
        case Op::Octave: {  // octave_grad . da, the weight and the footprint held constant
            const Type pt = rw_.new_inst(a).type;
            Inst g = rw_.new_inst(self);
            g.op = Op::OctaveGrad;
            g.type = pt;
            return emit(pt.width == 1 ? Op::Mul : Op::Dot, t, {rw_.emit(g), da()});
        }
        case Op::Sqrt: {  // da / (2 sqrt(a))
            const ValueId d = da();
            return emit(Op::Div, t, {d, emit(Op::Add, t, {self, self})});
        }
        case Op::Exp: return emit(Op::Mul, t, {self, da()});
        case Op::Exp2: return emit(Op::Mul, t, {emit(Op::Mul, t, {self, constant(t, 0.693147180559945309f)}), da()});
        case Op::Log: return emit(Op::Div, t, {da(), a});
        case Op::Log2: return emit(Op::Div, t, {da(), emit(Op::Mul, t, {a, constant(t, 0.693147180559945309f)})});
        case Op::Sin: return emit(Op::Mul, t, {emit(Op::Cos, t, {a}), da()});
        case Op::Cos: return emit(Op::Neg, t, {emit(Op::Mul, t, {emit(Op::Sin, t, {a}), da()})});
        case Op::Tan: {  // da / cos^2(a)
            const ValueId c = emit(Op::Cos, t, {a});
            return emit(Op::Div, t, {da(), emit(Op::Mul, t, {c, c})});
        }
        case Op::Pow: {  // a constant or uniform exponent: b a^(b-1) da
            const ValueId lower = emit(Op::Pow, t, {a, emit(Op::Sub, t, {b, constant(t, 1.0f)})});
            return emit(Op::Mul, t, {emit(Op::Mul, t, {b, lower}), da()});
        }
        case Op::Min:
        case Op::Max: {  // the derivative of the operand chosen (the first on ties)
            const ValueId first = emit(old.op == Op::Min ? Op::Le : Op::Ge, Type::boolean(t.width), {a, b});
            return emit(Op::Select, t, {first, da(), db()});
        }
        case Op::Select: return emit(Op::Select, t, {a, derivative(old.args[1], axis), derivative(old.args[2], axis)});
        case Op::Lerp: {  // a + t (b - a): da + t (db - da) + dt (b - a)
            const ValueId w = new_id_[old.args[2]];
            const ValueId d = da(), e = db(), dw = derivative(old.args[2], axis);
            return emit(Op::Add, t,
                        {emit(Op::Add, t, {d, emit(Op::Mul, t, {w, emit(Op::Sub, t, {e, d})})}),
                         emit(Op::Mul, t, {dw, emit(Op::Sub, t, {b, a})})});
        }
        case Op::Clamp: {  // min(max(x, lo), hi), as the op is defined
            const ValueId lo = b, hi = new_id_[old.args[2]];
            const ValueId m = emit(Op::Max, t, {a, lo});
            const ValueId dm = emit(Op::Select, t, {emit(Op::Ge, Type::boolean(t.width), {a, lo}), da(), db()});
            return emit(Op::Select, t,
                        {emit(Op::Le, Type::boolean(t.width), {m, hi}), dm, derivative(old.args[2], axis)});
        }
        case Op::Length:  // (a . da) / |a|
            return emit(Op::Div, t, {emit(Op::Dot, t, {a, da()}), self});
        case Op::Normalize: {  // (da - n (n . da)) / |a|
            const int n = t.width;
            const ValueId d = da();
            const ValueId along = broadcast(emit(Op::Dot, Type::f32(1), {self, d}), n);
            const ValueId len = broadcast(emit(Op::Length, Type::f32(1), {a}), n);
            return emit(Op::Div, t, {emit(Op::Sub, t, {d, emit(Op::Mul, t, {self, along})}), len});
        }
        default:  // differentiable_op let it through: the op table and the rules above disagree
            SMASH_ASSERT(false, "ir/op.hpp flags an op differentiable that analytic_derivatives has no rule for");
        }
    }

    Program& p_;
    detail::Rewrite& rw_;
    std::vector<ValueId>& new_id_;
    std::map<std::pair<ValueId, int>, ValueId> memo_;
    std::map<std::pair<int, int>, int> input_slots_;  // (input, axis) -> first word of its derivative
};

}  // namespace

bool has_analytic_derivative(const Program& p, ValueId v) {
    std::vector<int8_t> ok(p.insts.size(), -1);
    return differentiable_cone(p, ok, v);
}

bool analytic_derivatives(Program& p) {
    // Is every derivative's operand cone made of differentiable ops? (-1 unknown, 0 no, 1 yes)
    std::vector<int8_t> ok(p.insts.size(), -1);
    bool any = false;
    for (const Inst& i : p.insts) {
        if (i.op != Op::DerivX && i.op != Op::DerivY) continue;
        if (!differentiable_cone(p, ok, i.args[0])) return false;
        any = true;
    }
    if (!any) return false;

    detail::Rewrite rw(p);
    std::vector<ValueId> new_id(p.insts.size(), no_value);
    Differentiator diff(p, rw, new_id);  // p.insts stays the old list until finish()
    for (ValueId v = 0; v < p.insts.size(); ++v) {
        const Inst& i = p.insts[v];
        const ValueId id = (i.op == Op::DerivX || i.op == Op::DerivY)
                               ? diff.derivative(i.args[0], i.op == Op::DerivY ? 1 : 0)
                               : rw.emit(rw.remapped(v));
        new_id[v] = id;
        rw.map(v, id);
    }
    rw.finish();
    return true;
}

}  // namespace smash::ir
