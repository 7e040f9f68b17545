#include <cstring>

#include "rewrite.hpp"
#include "smash/ir/passes.hpp"

namespace smash::ir {

namespace {

bool is_const_splat(const Inst& i, float value) {
    if (i.op != Op::Const || !i.type.is_float()) return false;
    for (int c = 0; c < i.type.width; ++c)
        if (std::memcmp(&i.imm[c], &value, 4) != 0) return false;  // bit-exact: -0 is not +0
    return true;
}

}  // namespace

// Only identities that hold bit for bit under IEEE 754 (for non-signalling NaNs), so the pass is
// legal in the accurate tier: x*1 = x, x/1 = x, x-(+0) = x, x+(-0) = x, -(-x) = x. x+0 and x*0
// are not folded (-0 + 0 = +0; inf*0 = NaN).
void simplify(Program& p) {
    detail::Rewrite rw(p);
    for (ValueId v = 0; v < rw.old().size(); ++v) {
        Inst i = rw.remapped(v);
        auto arg = [&](int k) -> const Inst& { return rw.new_inst(i.args[k]); };
        ValueId same = no_value;
        switch (i.op) {
        case Op::Mul:
            if (is_const_splat(arg(1), 1.0f)) same = i.args[0];
            else if (is_const_splat(arg(0), 1.0f)) same = i.args[1];
            break;
        case Op::Div:
            if (is_const_splat(arg(1), 1.0f)) same = i.args[0];
            break;
        case Op::Sub:
            if (is_const_splat(arg(1), 0.0f)) same = i.args[0];
            break;
        case Op::Add:
            if (is_const_splat(arg(1), -0.0f)) same = i.args[0];
            else if (is_const_splat(arg(0), -0.0f)) same = i.args[1];
            break;
        case Op::Neg:
            if (arg(0).op == Op::Neg) same = arg(0).args[0];
            break;
        case Op::Swizzle: {
            // swizzle(swizzle(x)) = one swizzle of x; swizzle(construct) of one part = that part.
            const Inst& src = arg(0);
            if (src.op == Op::Swizzle) {
                Inst s = i;
                s.args[0] = src.args[0];
                for (int c = 0; c < i.type.width; ++c) s.swz[c] = src.swz[i.swz[c]];
                i = s;
            } else if (src.op == Op::Construct) {
                int start = 0;
                for (int a = 0; a < src.nargs; ++a) {
                    const int w = rw.new_inst(src.args[a]).type.width;
                    bool inside = true;
                    for (int c = 0; c < i.type.width; ++c) inside = inside && i.swz[c] >= start && i.swz[c] < start + w;
                    if (inside) {
                        Inst s = i;
                        s.args[0] = src.args[a];
                        for (int c = 0; c < i.type.width; ++c) s.swz[c] = static_cast<uint8_t>(i.swz[c] - start);
                        i = s;
                        break;
                    }
                    start += w;
                }
            }
            bool identity = i.type.width == rw.new_inst(i.args[0]).type.width;
            for (int c = 0; c < i.type.width; ++c) identity = identity && i.swz[c] == c;
            if (identity) same = i.args[0];
            break;
        }
        case Op::Select:
            if (arg(0).op == Op::Const) {
                bool all = true, none = true;
                for (int c = 0; c < i.type.width; ++c) (arg(0).imm[c] != 0 ? none : all) = false;
                if (all) same = i.args[1];
                if (none) same = i.args[2];
            }
            break;
        default: break;
        }
        rw.map(v, same != no_value ? same : rw.emit(i));
    }
    rw.finish();
}

}  // namespace smash::ir
