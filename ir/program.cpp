#include "smash/ir/program.hpp"

#include <cstring>

#include "smash/error.hpp"

namespace smash::ir {

namespace {

std::string op_error(Op op, const std::string& what) { return "IR: " + std::string(op_name(op)) + ": " + what; }

}  // namespace

bool op_from_name(std::string_view name, Op& out) {
    for (int i = 0; i < op_count; ++i)
        if (op_name(static_cast<Op>(i)) == name) {
            out = static_cast<Op>(i);
            return true;
        }
    return false;
}

bool Program::has_control_flow() const {
    for (const Inst& i : insts)
        if (op_is_control(i.op)) return true;
    return false;
}

std::string to_string(Type t) {
    if (t.is_void()) return "void";
    std::string s = t.is_float() ? "f32" : "bool";
    if (t.width != 1) s += "x" + std::to_string(t.width);
    return s;
}

const char* to_string(Tier t) { return t == Tier::Accurate ? "accurate" : "fast"; }

const char* to_string(Semantic s) {
    switch (s) {
    case Semantic::Param: return "Param";
    case Semantic::Point: return "Point";
    case Semantic::Vector: return "Vector";
    case Semantic::Normal: return "Normal";
    case Semantic::Color: return "Color";
    case Semantic::TexCoord: return "TexCoord";
    }
    return "?";
}

const char* to_string(TextureKind k) {
    switch (k) {
    case TextureKind::Tex1D: return "1d";
    case TextureKind::Tex2D: return "2d";
    case TextureKind::Tex3D: return "3d";
    case TextureKind::Cube: return "cube";
    }
    return "?";
}

int coordinate_width(TextureKind k) { return k == TextureKind::Tex1D ? 1 : k == TextureKind::Tex2D ? 2 : 3; }

const char* to_string(MatrixForm f) {
    switch (f) {
    case MatrixForm::Plain: return "plain";
    case MatrixForm::Transpose: return "transpose";
    case MatrixForm::Inverse: return "inverse";
    case MatrixForm::InverseTranspose: return "inverse_transpose";
    case MatrixForm::Adjoint: return "adjoint";
    case MatrixForm::AdjointTranspose: return "adjoint_transpose";
    }
    return "?";
}

bool operator==(const Inst& a, const Inst& b) {
    if (a.op != b.op || a.type != b.type || a.nargs != b.nargs || a.packed != b.packed || a.slot != b.slot ||
        a.args != b.args || a.swz != b.swz)
        return false;
    // Constants compare by bits so that -0 and +0, and NaN payloads, stay distinct.
    return std::memcmp(a.imm.data(), b.imm.data(), sizeof a.imm) == 0;
}

int Program::input_words() const {
    int n = 0;
    for (const Slot& s : inputs) n = std::max(n, s.word + s.words());
    return n;
}

int Program::output_words() const {
    int n = 0;
    for (const Slot& s : outputs) n = std::max(n, s.word + s.words());
    return n;
}

int Program::uniform_words() const {
    int n = 0;
    for (const UniformBlock& u : uniforms) n = std::max(n, u.offset + u.words);
    for (const TextureBinding& t : textures) n = std::max(n, t.offset + 2);
    return n;
}

Type result_type(Op op, const Type* a, int n, int swizzle_width) {
    const int arity = op_arity(op);
    if (arity >= 0 && n != arity)
        throw Error(op_error(op, "takes " + std::to_string(arity) + " operands, got " + std::to_string(n)));
    auto need_float = [&](int i) {
        if (!a[i].is_float())
            throw Error(
                op_error(op, "operand " + std::to_string(i) + " must be a float tuple, got " + to_string(a[i])));
    };
    auto need_same = [&](int i, int j) {
        if (a[i] != a[j])
            throw Error(op_error(op, "operands have different types: " + to_string(a[i]) + " and " + to_string(a[j])));
    };
    switch (op) {
    case Op::Const:
    case Op::Input:
    case Op::Uniform:
    case Op::Load: SMASH_ASSERT(false, "leaf types are set by the builder");
    case Op::Store:
        if (a[0].is_void()) throw Error(op_error(op, "operand has no value"));
        return Type::none();
    case Op::If:
    case Op::Break:
    case Op::Continue:
        if (a[0] != Type::boolean(1))
            throw Error(op_error(op, "needs a 1-component bool condition, got " + to_string(a[0])));
        return Type::none();
    case Op::Else:
    case Op::EndIf:
    case Op::Loop:
    case Op::Latch:
    case Op::EndLoop: return Type::none();
    case Op::Construct: {
        if (n < 1 || n > 4) throw Error(op_error(op, "takes 1 to 4 operands"));
        int w = 0;
        for (int i = 0; i < n; ++i) {
            if (a[i].scalar != a[0].scalar || a[i].is_void())
                throw Error(op_error(op, "operands must all be float or all bool"));
            w += a[i].width;
        }
        if (w > 4) throw Error(op_error(op, "result would have " + std::to_string(w) + " components (max 4)"));
        return {a[0].scalar, static_cast<uint8_t>(w)};
    }
    case Op::Swizzle:
        if (a[0].is_void()) throw Error(op_error(op, "operand has no value"));
        if (swizzle_width < 1 || swizzle_width > 4) throw Error(op_error(op, "needs 1 to 4 components"));
        return {a[0].scalar, static_cast<uint8_t>(swizzle_width)};
    case Op::Dot: need_float(0), need_same(0, 1); return Type::f32(1);
    case Op::Cross:
        need_float(0), need_same(0, 1);
        if (a[0].width != 3) throw Error(op_error(op, "needs 3-component operands"));
        return a[0];
    case Op::Length: need_float(0); return Type::f32(1);
    case Op::Normalize: need_float(0); return a[0];
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge:
    case Op::Eq:
    case Op::Ne: need_float(0), need_same(0, 1); return Type::boolean(a[0].width);
    case Op::DerivX:
    case Op::DerivY: need_float(0); return a[0];
    case Op::Lod: need_float(0), need_same(0, 1); return Type::f32(1);
    case Op::Sample:
        need_float(0);
        if (a[1] != Type::f32(1)) throw Error(op_error(op, "the level of detail must be an f32"));
        if (swizzle_width < 1 || swizzle_width > 4) throw Error(op_error(op, "textures have 1 to 4 channels"));
        return Type::f32(swizzle_width);
    case Op::Noise:
        need_float(0);
        if (a[0].width > 4) throw Error(op_error(op, "noise takes a 1- to 4-component point"));
        return Type::f32(1);
    case Op::NoiseGrad:
        need_float(0);
        if (a[0].width > 4) throw Error(op_error(op, "noise takes a 1- to 4-component point"));
        return a[0];
    case Op::Octave:
    case Op::OctaveGrad:
        if (n < 2 || n > 3) throw Error(op_error(op, "takes (point, weight) or (point, weight, footprint)"));
        need_float(0);
        if (a[0].width > 4) throw Error(op_error(op, "noise takes a 1- to 4-component point"));
        for (int k = 1; k < n; ++k)
            if (a[k] != Type::f32(1)) throw Error(op_error(op, "the weight and the footprint must be f32"));
        return op == Op::Octave ? Type::f32(1) : a[0];
    case Op::And:
    case Op::Or:
    case Op::Not:
        for (int i = 0; i < n; ++i)
            if (!a[i].is_bool()) throw Error(op_error(op, "operands must be bool tuples"));
        if (n == 2) need_same(0, 1);
        return a[0];
    case Op::Select:
        if (!a[0].is_bool() || a[0].width != a[1].width)
            throw Error(op_error(op, "condition must be a bool tuple as wide as the values"));
        need_same(1, 2);
        return a[1];
    case Op::Output:
        if (a[0].is_void()) throw Error(op_error(op, "operand has no value"));
        return Type::none();
    default:  // elementwise float ops
        for (int i = 0; i < n; ++i) need_float(i);
        for (int i = 1; i < n; ++i) need_same(0, i);
        return a[0];
    }
}

ValueId Builder::append(Inst inst) {
    for (int i = 0; i < inst.nargs; ++i)
        if (inst.args[i] >= p_.insts.size())
            throw Error(op_error(inst.op, "operand %" + std::to_string(inst.args[i]) + " is not defined before use"));
    if (inst.op != Op::Const && inst.op != Op::Input && inst.op != Op::Uniform && inst.op != Op::Load) {
        Type types[4];
        for (int i = 0; i < inst.nargs; ++i) types[i] = p_.insts[inst.args[i]].type;
        inst.type = result_type(inst.op, types, inst.nargs, inst.type.width);
    }
    p_.insts.push_back(inst);
    return static_cast<ValueId>(p_.insts.size() - 1);
}

ValueId Builder::constant(Type t, std::array<float, 4> values) {
    Inst i;
    i.op = Op::Const;
    i.type = t;
    for (int c = 0; c < 4; ++c) i.imm[c] = c < t.width ? values[c] : 0.0f;
    return append(i);
}

ValueId Builder::input(int index) {
    const Slot& s = p_.inputs.at(index);
    Inst i;
    i.op = Op::Input;
    i.type = Type::f32(s.width);
    i.slot = s.word;
    i.packed = s.packed;
    return append(i);
}

ValueId Builder::uniform(int offset, int width) {
    Inst i;
    i.op = Op::Uniform;
    i.type = Type::f32(width);
    i.slot = offset;
    return append(i);
}

ValueId Builder::construct(const std::vector<ValueId>& parts) {
    if (parts.size() == 1) return parts[0];
    Inst i;
    i.op = Op::Construct;
    if (parts.empty() || parts.size() > 4) throw Error(op_error(Op::Construct, "takes 1 to 4 operands"));
    i.nargs = static_cast<uint8_t>(parts.size());
    for (size_t k = 0; k < parts.size(); ++k) i.args[k] = parts[k];
    return append(i);
}

ValueId Builder::swizzle(ValueId v, const std::vector<int>& comps) {
    const Type t = type(v);
    bool identity = static_cast<int>(comps.size()) == t.width;
    for (size_t k = 0; k < comps.size(); ++k) {
        if (comps[k] < 0 || comps[k] >= t.width)
            throw Error(op_error(
                Op::Swizzle, "component " + std::to_string(comps[k]) + " of a " + to_string(t) + " does not exist"));
        identity = identity && comps[k] == static_cast<int>(k);
    }
    if (identity) return v;
    Inst i;
    i.op = Op::Swizzle;
    i.nargs = 1;
    i.args[0] = v;
    i.type.width = static_cast<uint8_t>(comps.size());
    for (size_t k = 0; k < comps.size() && k < 4; ++k) i.swz[k] = static_cast<uint8_t>(comps[k]);
    return append(i);
}

ValueId Builder::broadcast(ValueId scalar, int width) {
    if (type(scalar).width != 1) throw Error("IR: broadcast needs a 1-component value");
    return swizzle(scalar, std::vector<int>(width, 0));
}

ValueId Builder::unary(Op op, ValueId a) {
    Inst i;
    i.op = op;
    i.nargs = 1;
    i.args[0] = a;
    return append(i);
}

ValueId Builder::binary(Op op, ValueId a, ValueId b) {
    Inst i;
    i.op = op;
    i.nargs = 2;
    i.args[0] = a, i.args[1] = b;
    return append(i);
}

ValueId Builder::ternary(Op op, ValueId a, ValueId b, ValueId c) {
    Inst i;
    i.op = op;
    i.nargs = 3;
    i.args[0] = a, i.args[1] = b, i.args[2] = c;
    return append(i);
}

void Builder::output(int index, ValueId v) {
    const Slot& s = p_.outputs.at(index);
    if (type(v) != Type::f32(s.width))
        throw Error("IR: output '" + s.name + "' is " + to_string(Type::f32(s.width)) + " but the value is " +
                    to_string(type(v)));
    Inst i;
    i.op = Op::Output;
    i.nargs = 1;
    i.args[0] = v;
    i.slot = s.word;
    i.packed = s.packed;
    append(i);
}

}  // namespace smash::ir

namespace smash::ir {

int Builder::variable(Type t) {
    p_.vars.push_back(t);
    return static_cast<int>(p_.vars.size() - 1);
}

ValueId Builder::load(int var) {
    Inst i;
    i.op = Op::Load;
    i.type = p_.vars.at(var);
    i.slot = var;
    return append(i);
}

void Builder::store(int var, ValueId v) {
    if (type(v) != p_.vars.at(var))
        throw Error("IR: store of a " + to_string(type(v)) + " into a " + to_string(p_.vars.at(var)) + " variable");
    Inst i;
    i.op = Op::Store;
    i.nargs = 1;
    i.args[0] = v;
    i.slot = var;
    append(i);
}

void Builder::marker(Op op, ValueId cond) {
    Inst i;
    i.op = op;
    if (cond != no_value) {
        i.nargs = 1;
        i.args[0] = cond;
    }
    append(i);
}

}  // namespace smash::ir
