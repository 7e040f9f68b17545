#include <cmath>

#include "rewrite.hpp"
#include "smash/ir/passes.hpp"

namespace smash::ir {

// For units without noise support (the paper's section 7): each noise(p) becomes a trilinear
// lookup in a periodic noise texture. The texture tiles every `period` noise units, so every noise
// op after the first rotates its point by a rotation of its own (a fixed pseudo-random one per
// op): the octaves of a turbulence sum then tile along different axes and the repetition does not
// line up. The result is a noise of the same character, not the same values: the first op matches
// the built-in noise(p) where the lattice does not wrap (within the texture's linear
// interpolation, measured by tests/frontend/texture_test.cpp), the others are rotated copies. A
// 4D point folds its fourth component into the first three.
// Octaves are written out first (a unit without noise has no band-limited noise either).
void replace_noise_with_texture(Program& p, const TextureBinding& noise_texture, float period) {
    expand_octaves(p);
    bool any = false;
    for (const Inst& i : p.insts) any = any || i.op == Op::Noise;
    if (!any) return;
    TextureBinding t = noise_texture;
    t.offset = p.uniform_words();
    const int slot = static_cast<int>(p.textures.size());
    p.textures.push_back(t);

    detail::Rewrite rw(p);
    int k = 0;
    auto emit = [&](Inst i) { return rw.emit(i); };
    auto constant = [&](float a, float b, float c) {
        Inst i;
        i.op = Op::Const;
        i.type = Type::f32(3);
        i.imm = {a, b, c, 0};
        return emit(i);
    };
    auto binary = [&](Op op, ValueId a, ValueId b, Type type) {
        Inst i;
        i.op = op;
        i.type = type;
        i.nargs = 2;
        i.args = {a, b, no_value, no_value};
        return emit(i);
    };
    for (ValueId v = 0; v < rw.old().size(); ++v) {
        Inst i = rw.remapped(v);
        if (i.op != Op::Noise) {
            rw.map(v, rw.emit(i));
            continue;
        }
        const ValueId x = i.args[0];
        const int w = rw.new_inst(x).type.width;
        // Widen to 3 components (missing ones 0), or fold a 4th one in.
        ValueId p3 = x;
        if (w < 3) {
            Inst zero;
            zero.op = Op::Const;
            zero.type = Type::f32(3 - w);
            Inst c;
            c.op = Op::Construct;
            c.type = Type::f32(3);
            c.nargs = 2;
            c.args = {x, emit(zero), no_value, no_value};
            p3 = emit(c);
        } else if (w == 4) {
            Inst xyz, ww;
            xyz.op = ww.op = Op::Swizzle;
            xyz.nargs = ww.nargs = 1;
            xyz.args[0] = ww.args[0] = x;
            xyz.type = Type::f32(3);
            xyz.swz = {0, 1, 2, 0};
            ww.type = Type::f32(3);
            ww.swz = {3, 3, 3, 0};
            p3 = binary(Op::Add, emit(xyz), binary(Op::Mul, emit(ww), constant(0.57f, 0.31f, 0.19f), Type::f32(3)),
                        Type::f32(3));
        }
        // A rotation per noise op (about an axis and angle from the op's index), and the scale to
        // texture coordinates.
        const double angle = 1.3 * k, ax = std::sin(2.1 * k + 0.3), ay = std::cos(1.7 * k + 0.5), az = 0.6;
        const double len = std::sqrt(ax * ax + ay * ay + az * az);
        const double u[3] = {ax / len, ay / len, az / len}, c = std::cos(angle), s = std::sin(angle);
        ValueId rows[3];
        for (int r = 0; r < 3; ++r) {
            float m[3];
            for (int col = 0; col < 3; ++col) {
                const double cross = r == col ? 0 : ((r + 1) % 3 == col ? -1 : 1) * u[3 - r - col];
                m[col] = static_cast<float>(((r == col ? c : 0) + (1 - c) * u[r] * u[col] + s * cross) / period);
            }
            rows[r] = binary(Op::Dot, constant(m[0], m[1], m[2]), p3, Type::f32(1));
        }
        Inst q;
        q.op = Op::Construct;
        q.type = Type::f32(3);
        q.nargs = 3;
        q.args = {rows[0], rows[1], rows[2], no_value};
        const ValueId coord = emit(q);
        Inst lod;
        lod.op = Op::Const;
        lod.type = Type::f32(1);
        Inst sample;
        sample.op = Op::Sample;
        sample.type = Type::f32(1);
        sample.nargs = 2;
        sample.args = {coord, emit(lod), no_value, no_value};
        sample.slot = slot;
        rw.map(v, emit(sample));
        ++k;
    }
    rw.finish();
}

}  // namespace smash::ir
