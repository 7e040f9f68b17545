// The C shader API's values: constants, tuples, swizzles, ops by opcode, attribute reads, matrix
// products and texture lookups. Each call makes the capture-layer calls the C++ operator of the
// same meaning makes (operators.hpp, control.hpp, attribute.hpp, texture.hpp), with the C++
// compile-time checks (widths, kinds, conditions) made here at run time, before anything is
// recorded.
//
// The order in which nodes are recorded does not change the IR: the parser lowers expressions on
// demand from the statements (frontend/parse.cpp), so what must match the C++ is the DAG and, for
// variables, where a read is made relative to the statements. A variable operand is read when the
// call that uses it is made, as a C++ variable is read when its operator runs.
#include "sm_guard.hpp"
#include "sm_objects.hpp"
#include "sm_shader_state.hpp"
#include "smash/frontend/texture.hpp"

namespace smash::capi {

namespace {

enum class Rule : uint8_t {
    Unary,
    Add,
    Sub,
    Mul,
    Clamp,
    Lerp,
    Dot,
    Cross,
    Length,
    Noise,
    Compare,
    Logic,
    Not,
    Select,
    Projnorm
};

struct OpInfo {
    const char* name;
    ir::Op op;
    int arity;
    Rule rule;
};

// Indexed by opcode - SM_OP_NEG.
constexpr OpInfo ops[] = {
    {"SM_OP_NEG", ir::Op::Neg, 1, Rule::Unary},
    {"SM_OP_ADD", ir::Op::Add, 2, Rule::Add},
    {"SM_OP_SUB", ir::Op::Sub, 2, Rule::Sub},
    {"SM_OP_MUL", ir::Op::Mul, 2, Rule::Mul},
    {"SM_OP_DIV", ir::Op::Div, 2, Rule::Mul},
    {"SM_OP_ABS", ir::Op::Abs, 1, Rule::Unary},
    {"SM_OP_FLOOR", ir::Op::Floor, 1, Rule::Unary},
    {"SM_OP_FRAC", ir::Op::Frac, 1, Rule::Unary},
    {"SM_OP_MIN", ir::Op::Min, 2, Rule::Mul},
    {"SM_OP_MAX", ir::Op::Max, 2, Rule::Mul},
    {"SM_OP_CLAMP", ir::Op::Clamp, 3, Rule::Clamp},
    {"SM_OP_LERP", ir::Op::Lerp, 3, Rule::Lerp},
    {"SM_OP_SQRT", ir::Op::Sqrt, 1, Rule::Unary},
    {"SM_OP_RSQRT", ir::Op::Rsqrt, 1, Rule::Unary},
    {"SM_OP_EXP", ir::Op::Exp, 1, Rule::Unary},
    {"SM_OP_EXP2", ir::Op::Exp2, 1, Rule::Unary},
    {"SM_OP_LOG", ir::Op::Log, 1, Rule::Unary},
    {"SM_OP_LOG2", ir::Op::Log2, 1, Rule::Unary},
    {"SM_OP_SIN", ir::Op::Sin, 1, Rule::Unary},
    {"SM_OP_COS", ir::Op::Cos, 1, Rule::Unary},
    {"SM_OP_POW", ir::Op::Pow, 2, Rule::Mul},
    {"SM_OP_DOT", ir::Op::Dot, 2, Rule::Dot},
    {"SM_OP_CROSS", ir::Op::Cross, 2, Rule::Cross},
    {"SM_OP_LENGTH", ir::Op::Length, 1, Rule::Length},
    {"SM_OP_NORMALIZE", ir::Op::Normalize, 1, Rule::Unary},
    {"SM_OP_NOISE", ir::Op::Noise, 1, Rule::Noise},
    {"SM_OP_LT", ir::Op::Lt, 2, Rule::Compare},
    {"SM_OP_LE", ir::Op::Le, 2, Rule::Compare},
    {"SM_OP_GT", ir::Op::Gt, 2, Rule::Compare},
    {"SM_OP_GE", ir::Op::Ge, 2, Rule::Compare},
    {"SM_OP_EQ", ir::Op::Eq, 2, Rule::Compare},
    {"SM_OP_NE", ir::Op::Ne, 2, Rule::Compare},
    {"SM_OP_AND", ir::Op::And, 2, Rule::Logic},
    {"SM_OP_OR", ir::Op::Or, 2, Rule::Logic},
    {"SM_OP_NOT", ir::Op::Not, 1, Rule::Not},
    {"SM_OP_SELECT", ir::Op::Select, 3, Rule::Select},
    {"SM_OP_PROJNORM", ir::Op::Construct, 1, Rule::Projnorm},
    {"SM_OP_TAN", ir::Op::Tan, 1, Rule::Unary},
};
static_assert(sizeof ops / sizeof ops[0] == SM_OP_TAN - SM_OP_NEG + 1, "one entry per opcode");

[[noreturn]] void type_error(const CShader& s, const std::string& call, const std::string& what) {
    throw Coded{SM_INVALID_TYPE, where(s, call) + ": " + what};
}

std::string describe(const Value& v) {
    return std::to_string(v.width) + "-component " + (v.boolean ? std::string("condition") : kind_name(v.kind));
}

// The kind of a + b and a - b (value.hpp's additive_kind): Point - Point = Vector, Point +- Vector
// = Point, Param takes the other operand's kind, otherwise the left operand's.
SmKind additive(const CShader& s, const std::string& call, SmKind a, SmKind b, bool subtract) {
    if (a == SmKind::Point && b == SmKind::Point) {
        if (!subtract)
            type_error(s, call,
                       "adding two Points has no meaning; subtract them to get a Vector, or make one a Vector");
        return SmKind::Vector;
    }
    if (a == SmKind::Param) return b;
    if (b == SmKind::Point) return SmKind::Point;
    return a;
}

SmKind multiplicative(SmKind a, SmKind b) { return a == SmKind::Param ? b : a; }

// The width operands broadcast to: all equal, or 1 (operators.hpp's broadcast_dim / common_dim).
int common_width(const CShader& s, const std::string& call, const Value* v, int n) {
    int w = 1;
    for (int i = 0; i < n; ++i) w = std::max(w, v[i].width);
    for (int i = 0; i < n; ++i)
        if (v[i].width != 1 && v[i].width != w)
            type_error(s, call,
                       "operand " + std::to_string(i + 1) + " has " + std::to_string(v[i].width) +
                           " components and another " + std::to_string(w) +
                           "; use a swizzle (smSwizzle) or build a tuple (smConstruct)");
    return w;
}

detail::Handle widened(const Value& v, int width) { return detail::make_broadcast(materialize(v).node, width); }

unsigned apply(CShader& s, unsigned opcode, int count, const unsigned* operands, const std::string& call_name) {
    if (opcode < SM_OP_NEG || opcode > SM_OP_TAN)
        throw Coded{SM_INVALID_ENUM,
                    where(s, call_name) + ": " + std::to_string(opcode) + " is not an opcode (SM_OP_NEG .. SM_OP_TAN)"};
    const OpInfo& op = ops[opcode - SM_OP_NEG];
    const std::string call = call_name + "(" + op.name + ")";
    if (count != op.arity)
        throw Coded{SM_INVALID_VALUE, where(s, call) + ": takes " + std::to_string(op.arity) + " operand(s), got " +
                                          std::to_string(count)};
    if (!operands) throw Coded{SM_INVALID_VALUE, where(s, call) + " with a null operand pointer"};
    Value v[3];
    for (int i = 0; i < count; ++i) v[i] = lookup(s, operands[i], call, i + 1);
    // Conditions where the C++ takes SmCond, float values everywhere else.
    for (int i = 0; i < count; ++i) {
        const bool want_bool = op.rule == Rule::Logic || op.rule == Rule::Not || (op.rule == Rule::Select && i == 0);
        if (v[i].boolean != want_bool)
            type_error(s, call,
                       "operand " + std::to_string(i + 1) + " is a " + describe(v[i]) + "; it must be " +
                           (want_bool ? "a condition (from SM_OP_LT .. SM_OP_NE, SM_OP_AND, SM_OP_OR, SM_OP_NOT)"
                                      : "a value, not a condition (use SM_OP_SELECT to turn conditions into values)"));
    }
    using detail::make_node;
    detail::Handle h;
    SmKind kind = v[0].kind;
    int width = v[0].width;
    bool boolean = false;
    switch (op.rule) {
    case Rule::Unary: h = make_node(op.op, {}, {materialize(v[0]).node}); break;
    case Rule::Length:
    case Rule::Noise:
        if (op.rule == Rule::Noise && width > 4) type_error(s, call, "noise takes a 1- to 4-component point");
        h = make_node(op.op, {}, {materialize(v[0]).node});
        kind = SmKind::Param, width = 1;
        break;
    case Rule::Add:
    case Rule::Sub:
    case Rule::Mul:
    case Rule::Compare: {
        width = common_width(s, call, v, 2);
        kind = op.rule == Rule::Add || op.rule == Rule::Sub
                   ? additive(s, call, v[0].kind, v[1].kind, op.rule == Rule::Sub)
                   : multiplicative(v[0].kind, v[1].kind);
        const detail::Handle a = widened(v[0], width);
        h = make_node(op.op, {}, {a, widened(v[1], width)});
        boolean = op.rule == Rule::Compare;
        break;
    }
    case Rule::Clamp:
    case Rule::Lerp: {
        width = common_width(s, call, v, 3);
        const detail::Handle a = widened(v[0], width);
        const detail::Handle b = widened(v[1], width);
        h = make_node(op.op, {}, {a, b, widened(v[2], width)});
        break;
    }
    case Rule::Dot:
    case Rule::Cross:
        if (v[0].width != v[1].width || (op.rule == Rule::Cross && v[0].width != 3))
            type_error(s, call,
                       op.rule == Rule::Dot ? "the dot product needs operands of one width, got " + describe(v[0]) +
                                                  " and " + describe(v[1])
                                            : "the cross product needs two 3-component operands");
        {
            const detail::Handle a = materialize(v[0]).node;
            h = make_node(op.op, {}, {a, materialize(v[1]).node});
        }
        kind = op.rule == Rule::Dot ? SmKind::Param : SmKind::Vector;
        width = op.rule == Rule::Dot ? 1 : 3;
        break;
    case Rule::Logic:
        if (v[0].width != v[1].width)
            type_error(s, call, "conditions of different widths: " + describe(v[0]) + " and " + describe(v[1]));
        [[fallthrough]];
    case Rule::Not: {
        const detail::Handle a = materialize(v[0]).node;
        h = count == 1 ? make_node(op.op, {}, {a}) : make_node(op.op, {}, {a, materialize(v[1]).node});
        boolean = true;
        break;
    }
    case Rule::Select: {
        width = common_width(s, call, v + 1, 2);
        if (v[0].width != 1 && v[0].width != width)
            type_error(
                s, call,
                "select needs a 1-component condition or one as wide as the values (" + std::to_string(width) + ")");
        kind = multiplicative(v[1].kind, v[2].kind);
        // As cond(): the condition is broadcast before the values are read.
        const detail::Handle c = v[0].width == 1 && width > 1 ? detail::make_broadcast(v[0].node, width) : v[0].node;
        const detail::Handle a = widened(v[1], width);
        h = make_node(op.op, {}, {c, a, widened(v[2], width)});
        break;
    }
    case Rule::Projnorm: {
        if (width != 3 && width != 4) type_error(s, call, "projnorm takes a 3- or 4-component point");
        const float one = 1.0f;
        const detail::Handle p = materialize(v[0]).node;
        if (width == 3) {
            h = make_node(ir::Op::Construct, {}, {p, detail::make_constant(1, &one)});
        } else {
            const int xyz[] = {0, 1, 2}, w[] = {3};
            const detail::Handle a = detail::make_swizzle(p, 4, 3, xyz);
            const detail::Handle q =
                make_node(ir::Op::Div, {}, {a, detail::make_broadcast(detail::make_swizzle(p, 4, 1, w), 3)});
            h = make_node(ir::Op::Construct, {}, {q, detail::make_constant(1, &one)});
        }
        width = 4;
        break;
    }
    }
    return add_value(s, h, kind, width, boolean);
}

int op_call(unsigned opcode, int count, const unsigned* operands, unsigned* value, const char* call) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing(call);
        if (!value) throw Coded{SM_INVALID_VALUE, where(s, call) + " with a null result pointer"};
        *value = apply(s, opcode, count, operands, call);
    });
}

// SM_MATRIX_* as the frontend's matrix reference: a base form and whether it is transposed.
void matrix_form(const CShader& s, const std::string& call, unsigned form, ir::MatrixForm& base, bool& transposed) {
    if (form < SM_MATRIX_PLAIN || form > SM_MATRIX_ADJOINT_TRANSPOSE)
        throw Coded{SM_INVALID_ENUM, where(s, call) + ": the form must be SM_MATRIX_PLAIN, _TRANSPOSE, _INVERSE, "
                                                      "_INVERSE_TRANSPOSE, _ADJOINT or _ADJOINT_TRANSPOSE"};
    const int k = static_cast<int>(form - SM_MATRIX_PLAIN);
    base = static_cast<ir::MatrixForm>(k & ~1);  // Plain, Inverse, Adjoint
    transposed = (k & 1) != 0;
}

// attribute.hpp's matrix_times: M * v for a matrix reference (base form, transposed).
unsigned matrix_times(CShader& s, const AttributeInfo& m, ir::MatrixForm base, bool transposed, const Value& v) {
    const bool affine3 = m.shape == SmMatrixShape::Affine && !transposed && v.width == 3;
    const int rows = affine3 ? 3 : 4;
    const bool append_one = v.width == 3 && v.kind == SmKind::Point;
    const detail::Handle h = detail::matrix_times_column(m.id, detail::matrix_form(base, transposed), rows,
                                                         materialize(v).node, v.width, append_one);
    return add_value(s, h, v.kind, rows, false);
}

int product(const char* matrix, unsigned form, unsigned vector, unsigned* value, bool row, const char* call) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing(call);
        if (!value) throw Coded{SM_INVALID_VALUE, where(s, call) + " with a null result pointer"};
        ir::MatrixForm base;
        bool transposed;
        matrix_form(s, call, form, base, transposed);
        const Value v = lookup(s, vector, call, row ? 1 : 2);
        const AttributeInfo m = find_attribute(matrix, where(s, call));
        if (!m.matrix) type_error(s, call, "'" + std::string(matrix) + "' is a tuple attribute, not a matrix");
        if (v.boolean || (v.width != 3 && v.width != 4))
            type_error(s, call, "matrices act on 3- or 4-component values, not a " + describe(v));
        if (!row && v.kind == SmKind::Normal)
            type_error(s, call,
                       "a Normal on the right of a matrix is not transformed as a normal; use smTimesMatrix(n, m, "
                       "SM_MATRIX_INVERSE) (the normal as a row vector times the inverse)");
        if (!row) return void(*value = matrix_times(s, m, base, transposed, v));
        // v * M = transpose(M) * v; a 3-component direction meets only the upper 3x3 block.
        if (v.width == 3 && (v.kind == SmKind::Normal || v.kind == SmKind::Vector)) {
            const detail::Handle h = detail::matrix_times_column(m.id, detail::matrix_form(base, !transposed), 3,
                                                                 materialize(v).node, 3, false);
            *value = add_value(s, h, v.kind, 3, false);
        } else {
            *value = matrix_times(s, m, base, !transposed, v);
        }
    });
}

int texture(const char* name, unsigned coord, const unsigned* level, unsigned* value, const char* call) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing(call);
        if (!value) throw Coded{SM_INVALID_VALUE, where(s, call) + " with a null result pointer"};
        const TextureInfo t = find_texture(name, where(s, call));
        const Value c = lookup(s, coord, call, 2);
        const int dim = ir::coordinate_width(t.kind);
        if (c.boolean || c.width != dim)
            type_error(s, call,
                       "texture '" + std::string(name) + "' (" + ir::to_string(t.kind) + ") takes a " +
                           std::to_string(dim) + "-component coordinate, not a " + describe(c));
        if (!level)
            return void(*value = add_value(s, detail::sample_texture(t.id, materialize(c).node, dim), SmKind::Color,
                                           t.channels, false));
        const Value l = lookup(s, *level, call, 3);
        if (l.boolean || l.width != 1) type_error(s, call, "a MIP level is one number, not a " + describe(l));
        const detail::Handle ch = materialize(c).node;
        *value =
            add_value(s, detail::sample_texture_at(t.id, ch, materialize(l).node), SmKind::Color, t.channels, false);
    });
}

}  // namespace

}  // namespace smash::capi

using namespace smash;
using namespace smash::capi;

extern "C" {

int smConstant(unsigned semantic, int components, const float* values, unsigned* value) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing("smConstant");
        SmKind kind;
        if (!kind_of_semantic(semantic, kind))
            throw Coded{SM_INVALID_ENUM, where(s, "smConstant") + ": the semantic must be SM_PARAM .. SM_TEXCOORD"};
        if (components < 1 || components > 4)
            throw Coded{SM_INVALID_VALUE,
                        where(s, "smConstant") + ": " + std::to_string(components) + " components; values have 1 to 4"};
        if (!values || !value) throw Coded{SM_INVALID_VALUE, where(s, "smConstant") + " with a null pointer"};
        *value = add_value(s, detail::make_constant(components, values), kind, components, false);
    });
}

int smConstant1f(float x, unsigned* value) { return smConstant(SM_PARAM, 1, &x, value); }

int smConstruct(unsigned semantic, int count, const unsigned* parts, unsigned* value) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing("smConstruct");
        SmKind kind;
        if (!kind_of_semantic(semantic, kind))
            throw Coded{SM_INVALID_ENUM, where(s, "smConstruct") + ": the semantic must be SM_PARAM .. SM_TEXCOORD"};
        if (count < 1 || count > 4 || !parts || !value)
            throw Coded{SM_INVALID_VALUE, where(s, "smConstruct") + ": 1 to 4 parts and a result pointer"};
        Value v[4];
        int width = 0;
        for (int i = 0; i < count; ++i) {
            v[i] = lookup(s, parts[i], "smConstruct", i + 1);
            if (v[i].boolean)
                type_error(s, "smConstruct",
                           "part " + std::to_string(i + 1) + " is a condition; tuples are made of values");
            width += v[i].width;
        }
        if (width > 4)
            type_error(s, "smConstruct",
                       "the parts have " + std::to_string(width) + " components; tuples have at most 4");
        detail::Handle h[4];
        for (int i = 0; i < count; ++i) h[i] = materialize(v[i]).node;
        using detail::make_node;
        // As make_tuple: one part is that value itself (of the new kind).
        const detail::Handle t = count == 1   ? h[0]
                                 : count == 2 ? make_node(ir::Op::Construct, {}, {h[0], h[1]})
                                 : count == 3 ? make_node(ir::Op::Construct, {}, {h[0], h[1], h[2]})
                                              : make_node(ir::Op::Construct, {}, {h[0], h[1], h[2], h[3]});
        *value = add_value(s, t, kind, width, false);
    });
}

int smSwizzle(unsigned operand, int count, const int* components, unsigned* value) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing("smSwizzle");
        if (count < 1 || count > 4 || !components || !value)
            throw Coded{SM_INVALID_VALUE, where(s, "smSwizzle") + ": 1 to 4 components and a result pointer"};
        const Value v = lookup(s, operand, "smSwizzle", 1);
        for (int i = 0; i < count; ++i)
            if (components[i] < 0 || components[i] >= v.width)
                throw Coded{SM_INVALID_VALUE, where(s, "smSwizzle") + ": component " + std::to_string(components[i]) +
                                                  " of a " + describe(v) + " does not exist (components are 0.." +
                                                  std::to_string(v.width - 1) + ")"};
        *value = add_value(s, detail::make_swizzle(materialize(v).node, v.width, count, components), v.kind, count,
                           v.boolean);
    });
}

int smOp(unsigned opcode, int count, const unsigned* operands, unsigned* value) {
    return op_call(opcode, count, operands, value, "smOp");
}
int smOp1(unsigned opcode, unsigned a, unsigned* value) { return op_call(opcode, 1, &a, value, "smOp1"); }
int smOp2(unsigned opcode, unsigned a, unsigned b, unsigned* value) {
    const unsigned v[] = {a, b};
    return op_call(opcode, 2, v, value, "smOp2");
}
int smOp3(unsigned opcode, unsigned a, unsigned b, unsigned c, unsigned* value) {
    const unsigned v[] = {a, b, c};
    return op_call(opcode, 3, v, value, "smOp3");
}

int smReadAttribute(const char* name, unsigned* value) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing("smReadAttribute");
        if (!value) throw Coded{SM_INVALID_VALUE, where(s, "smReadAttribute") + " with a null result pointer"};
        const AttributeInfo a = find_attribute(name, where(s, "smReadAttribute"));
        if (a.matrix)
            type_error(s, "smReadAttribute",
                       "'" + std::string(name) + "' is a matrix; use it in smMatrixTimes or smTimesMatrix");
        *value = add_value(s, detail::read_attribute(a.id, ir::MatrixForm::Plain, a.width, 0, a.width), a.kind, a.width,
                           false);
    });
}

int smMatrixTimes(const char* matrix, unsigned form, unsigned vector, unsigned* value) {
    return product(matrix, form, vector, value, false, "smMatrixTimes");
}
int smTimesMatrix(unsigned vector, const char* matrix, unsigned form, unsigned* value) {
    return product(matrix, form, vector, value, true, "smTimesMatrix");
}

int smTexture(const char* name, unsigned coord, unsigned* value) {
    return texture(name, coord, nullptr, value, "smTexture");
}
int smTextureLevel(const char* name, unsigned coord, unsigned level, unsigned* value) {
    return texture(name, coord, &level, value, "smTextureLevel");
}

}  // extern "C"
