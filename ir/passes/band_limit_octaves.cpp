#include <map>

#include "rewrite.hpp"
#include "smash/ir/passes.hpp"

namespace smash::ir {

namespace {

Inst make(Op op, Type type, std::initializer_list<ValueId> args) {
    Inst i;
    i.op = op;
    i.type = type;
    i.nargs = uint8_t(args.size());
    int k = 0;
    for (ValueId a : args) i.args[size_t(k++)] = a;
    return i;
}

}  // namespace

// The footprint is taken of the octave's point before its frequency: one per point, shared by all
// its octaves (each scales it by its own frequency). It is the geometric mean of the lengths of
// the point's screen derivatives, sqrt(|dp/dx| |dp/dy|), the side of a square of the pixel's
// footprint area (at most, for derivatives at right angles) as OSL's filterwidth of a point:
// their maximum over-blurs where a surface is seen at a grazing angle (measured on the peer
// marble against a 16x16-sample reference: docs/precision.md). Overflow gives inf (faded),
// underflow 0 (kept), 0 * inf NaN (kept). The first octave (frequency 1) stays whole:
// a pixel wider than the noise's lattice still shows the turbulence's base pattern.
bool band_limit_octaves(Program& p) {
    if (!p.band_limit) return false;
    bool any = false;
    for (const Inst& i : p.insts) any = any || (i.op == Op::Octave && i.nargs == 2 && i.imm[0] > 1);
    if (!any) return false;
    detail::Rewrite rw(p);
    std::map<ValueId, ValueId> footprint;  // new point -> its footprint
    int depth = 0;
    bool changed = false;
    for (ValueId v = 0; v < rw.old().size(); ++v) {
        Inst i = rw.remapped(v);
        if (i.op == Op::If || i.op == Op::Loop) ++depth;
        if (i.op == Op::EndIf || i.op == Op::EndLoop) --depth;
        if (i.op == Op::Octave && i.nargs == 2 && i.imm[0] > 1 && depth == 0 &&
            has_analytic_derivative(p, p.insts[v].args[0])) {
            const ValueId point = i.args[0];
            auto it = footprint.find(point);
            if (it == footprint.end()) {
                const Type t = rw.new_inst(point).type;
                const ValueId dx = rw.emit(make(Op::Length, Type::f32(1), {rw.emit(make(Op::DerivX, t, {point}))}));
                const ValueId dy = rw.emit(make(Op::Length, Type::f32(1), {rw.emit(make(Op::DerivY, t, {point}))}));
                const ValueId area = rw.emit(make(Op::Mul, Type::f32(1), {dx, dy}));
                it = footprint.emplace(point, rw.emit(make(Op::Sqrt, Type::f32(1), {area}))).first;
            }
            i.args[2] = it->second;
            i.nargs = 3;
            changed = true;
        }
        rw.map(v, rw.emit(i));
    }
    rw.finish();
    return changed;
}

// alpha * |noise(p * f)| as turbulence() wrote it before octaves were ops of their own: the
// frequency a broadcast constant, the weight on the left.
bool expand_octaves(Program& p) {
    bool any = false;
    for (const Inst& i : p.insts) any = any || (i.op == Op::Octave && i.nargs == 2);
    if (!any) return false;
    detail::Rewrite rw(p);
    for (ValueId v = 0; v < rw.old().size(); ++v) {
        Inst i = rw.remapped(v);
        if (i.op != Op::Octave || i.nargs != 2) {
            rw.map(v, rw.emit(i));
            continue;
        }
        const Type t = rw.new_inst(i.args[0]).type;
        ValueId point = i.args[0];
        if (i.imm[0] != 1.0f) {
            Inst f;
            f.op = Op::Const;
            f.type = Type::f32(1);
            f.imm = {i.imm[0], i.imm[0], i.imm[0], i.imm[0]};
            ValueId scale = rw.emit(f);
            if (t.width > 1) {
                Inst b = make(Op::Swizzle, t, {scale});
                b.swz = {0, 0, 0, 0};
                scale = rw.emit(b);
            }
            point = rw.emit(make(Op::Mul, t, {point, scale}));
        }
        ValueId n = rw.emit(make(Op::Noise, Type::f32(1), {point}));
        if (i.imm[1] != 0) n = rw.emit(make(Op::Abs, Type::f32(1), {n}));
        rw.map(v, rw.emit(make(Op::Mul, Type::f32(1), {i.args[1], n})));
    }
    rw.finish();
    return true;
}

}  // namespace smash::ir
