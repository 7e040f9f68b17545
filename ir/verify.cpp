#include "smash/ir/verify.hpp"

#include "smash/error.hpp"
#include "smash/ir/printer.hpp"

namespace smash::ir {

namespace {

[[noreturn]] void fail(const Program& p, size_t v, const std::string& what) {
    throw Error("IR verifier: shader '" + p.name + "', instruction %" + std::to_string(v) + ": " + what);
}

}  // namespace

void verify(const Program& p) {
    constexpr int max_words = 255;
    if (p.input_words() > max_words || p.output_words() > max_words)
        throw Error("shader '" + p.name + "': packets hold at most 255 words, this shader has " +
                    std::to_string(p.input_words()) + " input and " + std::to_string(p.output_words()) +
                    " output words; pack values (Param2us) or split the shader");
    const int in_words = p.input_words(), out_words = p.output_words(), regs = p.uniform_words();
    std::vector<bool> written(out_words, false);
    // Regions: 0 is the program; If, Else and Loop open one. A value may be used in its own
    // region and in regions nested inside it.
    struct Open {
        Op kind;  // If (then part), Else, Loop
        int id;
        bool latched;  // loops: the latch was seen
    };
    std::vector<Open> open;
    std::vector<int> parent{-1};
    std::vector<int> region_of(p.insts.size(), 0);
    auto current = [&] { return open.empty() ? 0 : open.back().id; };
    auto encloses = [&](int outer, int inner) {
        for (int r = inner; r >= 0; r = parent[r])
            if (r == outer) return true;
        return false;
    };
    auto push_region = [&](Op kind) {
        parent.push_back(current());
        open.push_back({kind, static_cast<int>(parent.size() - 1), false});
    };
    for (size_t v = 0; v < p.insts.size(); ++v) {
        const Inst& i = p.insts[v];
        region_of[v] = current();
        const int arity = op_arity(i.op);
        if (arity >= 0 ? i.nargs != arity : (i.nargs < 1 || i.nargs > 4))
            fail(p, v, "wrong operand count " + std::to_string(i.nargs));
        Type types[4];
        for (int a = 0; a < i.nargs; ++a) {
            if (i.args[a] >= v) fail(p, v, "operand %" + std::to_string(i.args[a]) + " is not defined before use");
            types[a] = p.insts[i.args[a]].type;
            if (types[a].is_void()) fail(p, v, "operand %" + std::to_string(i.args[a]) + " has no value");
            if (!encloses(region_of[i.args[a]], current()))
                fail(p, v,
                     "operand %" + std::to_string(i.args[a]) +
                         " is defined inside a control region that does not enclose this use");
        }
        const int words = i.packed ? 1 : i.type.width;
        switch (i.op) {
        case Op::Const:
        case Op::Uniform:
        case Op::Input:
            if (i.type.width < 1 || i.type.width > 4 || i.type.is_void()) fail(p, v, "bad leaf type");
            if (i.packed && (i.op != Op::Input || i.type.width != 2)) fail(p, v, "only 2-wide inputs pack");
            if (i.op == Op::Input && (i.slot < 0 || i.slot + words > in_words))
                fail(p, v, "input word " + std::to_string(i.slot) + " is outside the input packet");
            if (i.op == Op::Uniform && (i.slot < 0 || i.slot + i.type.width > regs))
                fail(p, v, "register " + std::to_string(i.slot) + " is outside the uniform blocks");
            break;
        case Op::Sample:
        case Op::Lod: {
            if (i.slot < 0 || i.slot >= static_cast<int>(p.textures.size())) fail(p, v, "no such texture");
            const TextureBinding& t = p.textures[i.slot];
            if (types[0].width != coordinate_width(t.kind))
                fail(p, v,
                     "texture '" + t.name + "' takes " + std::to_string(coordinate_width(t.kind)) +
                         "-component coordinates");
            if (i.op == Op::Sample && i.type.width != t.channels)
                fail(p, v, "sample width differs from the texture's channels");
            if (i.op == Op::Lod && types[1] != types[0])
                fail(p, v, "lod takes two derivatives of the coordinate's type");
            if (t.offset < 0 || t.offset + 2 > regs)
                fail(p, v, "the texture's descriptor registers are outside the uniform blocks");
            break;
        }
        case Op::DerivX:
        case Op::DerivY:
            if (current() != 0) fail(p, v, "derivatives are taken at the top level, not under control flow");
            if (i.type != types[0]) fail(p, v, "derivative type differs from its operand's");
            break;
        case Op::Load:
            if (i.slot < 0 || i.slot >= static_cast<int>(p.vars.size())) fail(p, v, "no such variable");
            if (i.type != p.vars[i.slot]) fail(p, v, "load type differs from the variable's");
            break;
        case Op::Store:
            if (i.slot < 0 || i.slot >= static_cast<int>(p.vars.size())) fail(p, v, "no such variable");
            if (types[0] != p.vars[i.slot]) fail(p, v, "stored value's type differs from the variable's");
            break;
        case Op::If:
        case Op::Break:
        case Op::Continue:
            if (types[0] != Type::boolean(1)) fail(p, v, "the condition must be a 1-component bool");
            if (i.op == Op::If) {
                push_region(Op::If);
            } else {
                bool in_loop = false;
                for (const Open& o : open) in_loop = in_loop || o.kind == Op::Loop;
                if (!in_loop) fail(p, v, std::string(op_name(i.op)) + " outside a loop");
            }
            break;
        case Op::Else:
            if (open.empty() || open.back().kind != Op::If) fail(p, v, "else without an open if");
            open.pop_back();
            push_region(Op::Else);
            break;
        case Op::EndIf:
            if (open.empty() || (open.back().kind != Op::If && open.back().kind != Op::Else))
                fail(p, v, "endif without an open if");
            open.pop_back();
            break;
        case Op::Loop: push_region(Op::Loop); break;
        case Op::Latch:
            // The latch part is a region of its own (same parent as the body): lanes that
            // continued never ran the rest of the body, so its values do not reach the latch.
            if (open.empty() || open.back().kind != Op::Loop || open.back().latched)
                fail(p, v, "a latch belongs directly in a loop, once");
            open.pop_back();
            push_region(Op::Loop);
            open.back().latched = true;
            break;
        case Op::EndLoop:
            if (open.empty() || open.back().kind != Op::Loop) fail(p, v, "endloop without an open loop");
            if (!open.back().latched) fail(p, v, "loop without a latch");
            open.pop_back();
            break;
        case Op::Output: {
            if (current() != 0) fail(p, v, "outputs are written at the top level, not under control flow");
            const int ow = i.packed ? 1 : types[0].width;
            if (i.packed && types[0] != Type::f32(2)) fail(p, v, "packed outputs take f32x2");
            if (i.slot < 0 || i.slot + ow > out_words) fail(p, v, "output word outside the output packet");
            for (int w = i.slot; w < i.slot + ow; ++w) {
                if (written[w]) fail(p, v, "output word " + std::to_string(w) + " is written twice");
                written[w] = true;
            }
            break;
        }
        default: {
            Type t;
            try {
                t = result_type(i.op, types, i.nargs, i.type.width);
            } catch (const Error& e) {
                fail(p, v, e.what());
            }
            if (t != i.type) fail(p, v, "type is " + to_string(i.type) + ", operands give " + to_string(t));
            if (i.op == Op::Swizzle)
                for (int c = 0; c < i.type.width; ++c)
                    if (i.swz[c] >= types[0].width) fail(p, v, "swizzle component out of range");
        }
        }
    }
    if (!open.empty())
        throw Error("IR verifier: shader '" + p.name + "': " + std::string(op_name(open.back().kind)) +
                    " is never closed");
    for (int w = 0; w < out_words; ++w)
        if (!written[w])
            throw Error("IR verifier: shader '" + p.name + "': output word " + std::to_string(w) + " is never written");
}

}  // namespace smash::ir
