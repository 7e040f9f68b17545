#include "smash/ir/printer.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace smash::ir {

namespace {

std::string print_float(float f) {
    char buf[32];
    if (std::isfinite(f)) {
        std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(f));
    } else {
        uint32_t bits;
        std::memcpy(&bits, &f, 4);
        std::snprintf(buf, sizeof buf, "0x%08x", bits);
    }
    return buf;
}

void print_slot(std::string& s, const char* kind, int index, const Slot& slot) {
    s += std::string(kind) + " " + std::to_string(index) + " " + slot.name + ": " + to_string(slot.semantic) +
         std::to_string(slot.width) + (slot.packed ? "us" : "f") + " word " + std::to_string(slot.word);
    if (slot.derivative_of >= 0)
        s += std::string(" d/d") + (slot.derivative_axis ? "y" : "x") + " of input " +
             std::to_string(slot.derivative_of);
    s += "\n";
}

}  // namespace

std::string print(const Program& p) {
    std::string s = "shader " + p.name + " depth " + std::to_string(p.depth) + " tier " + to_string(p.tier) + "\n";
    for (size_t i = 0; i < p.inputs.size(); ++i) print_slot(s, "input", static_cast<int>(i), p.inputs[i]);
    for (size_t i = 0; i < p.outputs.size(); ++i) print_slot(s, "output", static_cast<int>(i), p.outputs[i]);
    for (const UniformBlock& u : p.uniforms)
        s += "uniform " + u.name + " " + to_string(u.form) + " reg " + std::to_string(u.offset) + " words " +
             std::to_string(u.words) + "\n";
    static const char* wraps[] = {"repeat", "clamp", "mirror"};
    static const char* mips[] = {"none", "nearest", "linear"};
    for (size_t k = 0; k < p.textures.size(); ++k) {
        const TextureBinding& t = p.textures[k];
        s += "texture " + std::to_string(k) + " " + t.name + ": " + to_string(t.kind) + " x" +
             std::to_string(t.channels) + (t.format ? " unorm8" : "") + (t.filter ? " linear" : " nearest") + " mip " +
             mips[t.mip] + " wrap " + wraps[t.wrap[0]] + "," + wraps[t.wrap[1]] + "," + wraps[t.wrap[2]] + " reg " +
             std::to_string(t.offset) + "\n";
    }
    for (size_t k = 0; k < p.vars.size(); ++k) s += "var " + std::to_string(k) + ": " + to_string(p.vars[k]) + "\n";
    if (p.has_control_flow()) s += "loop_limit " + std::to_string(p.loop_limit) + "\n";
    static const char comp[] = "xyzw";
    int depth = 0;
    for (size_t v = 0; v < p.insts.size(); ++v) {
        const Inst& i = p.insts[v];
        if (i.op == Op::Else || i.op == Op::EndIf || i.op == Op::Latch || i.op == Op::EndLoop) --depth;
        std::string line(2 * std::max(depth, 0), ' ');
        if (i.op == Op::If || i.op == Op::Else || i.op == Op::Loop || i.op == Op::Latch) ++depth;
        line += i.type.is_void() ? "" : "%" + std::to_string(v) + " = ";
        line += std::string(op_name(i.op));
        if (!i.type.is_void()) line += " " + to_string(i.type);
        switch (i.op) {
        case Op::Const:
            for (int c = 0; c < i.type.width; ++c) line += (c ? ", " : " ") + print_float(i.imm[c]);
            break;
        case Op::Input:
        case Op::Output: line += " word " + std::to_string(i.slot) + (i.packed ? " packed" : ""); break;
        case Op::Uniform: line += " reg " + std::to_string(i.slot); break;
        case Op::Load:
        case Op::Store: line += " var " + std::to_string(i.slot); break;
        case Op::Sample:
        case Op::Lod: line += " texture " + std::to_string(i.slot); break;
        case Op::Octave:
        case Op::OctaveGrad:
            line += std::string(i.imm[1] != 0 ? " abs" : " signed") + " frequency " + print_float(i.imm[0]) + " mean " +
                    print_float(i.imm[2]);
            break;
        default: break;
        }
        for (int a = 0; a < i.nargs; ++a) line += (a ? ", %" : " %") + std::to_string(i.args[a]);
        if (i.op == Op::Swizzle) {
            line += " .";
            for (int c = 0; c < i.type.width; ++c) line += comp[i.swz[c]];
        }
        s += line + "\n";
    }
    return s;
}

}  // namespace smash::ir
