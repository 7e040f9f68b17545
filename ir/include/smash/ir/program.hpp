// ir::Program, a shader in SSA form: a list of instructions in execution order, plus the
// layout of its packet inputs, outputs and constant registers. Also the Builder that makes it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "smash/ir/op.hpp"
#include "smash/ir/type.hpp"

namespace smash::ir {

using ValueId = uint32_t;
inline constexpr ValueId no_value = 0xffffffffu;

// How math ops are lowered (docs/precision.md): accurate meets the tight bounds, fast the looser ones.
enum class Tier : uint8_t { Accurate, Fast };
const char* to_string(Tier t);

// One SSA instruction. Its ValueId is its index in Program::insts; operands come earlier.
struct Inst {
    Op op = Op::Const;
    Type type;
    uint8_t nargs = 0;
    bool packed = false;  // Input/Output: two u16 in one word
    std::array<ValueId, 4> args{no_value, no_value, no_value, no_value};
    std::array<float, 4> imm{};    // Const components
    std::array<uint8_t, 4> swz{};  // Swizzle component indices
    int32_t slot = -1;             // Input/Output first word, Uniform register, Load/Store variable

    friend bool operator==(const Inst&, const Inst&);
};

// What a packet word group means to a human and to checked mode (the paper's type names).
enum class Semantic : uint8_t { Param, Point, Vector, Normal, Color, TexCoord };
const char* to_string(Semantic s);

// A packet input or output in declaration order.
struct Slot {
    std::string name;
    Semantic semantic = Semantic::Param;
    uint8_t width = 1;    // components
    bool packed = false;  // Param2us: 2 components in 1 word
    int32_t word = 0;     // first word in the packet
    // An input added by analytic_derivatives(): the screen-space derivative of
    // inputs[derivative_of] along x (axis 0) or y (axis 1), per pixel, filled by the rasterizer.
    int32_t derivative_of = -1;
    uint8_t derivative_axis = 0;
    int words() const { return packed ? 1 : width; }
};

// Which form of a matrix attribute a constant register block holds.
enum class MatrixForm : uint8_t { Plain, Transpose, Inverse, InverseTranspose, Adjoint, AdjointTranspose };
const char* to_string(MatrixForm f);

// A block of constant registers holding an attribute's current value, loaded when bound.
struct UniformBlock {
    uint32_t attribute = 0;  // frontend attribute id
    std::string name;        // for dumps and errors
    MatrixForm form = MatrixForm::Plain;
    int32_t offset = 0;  // first register (float)
    int32_t words = 0;
};

// A texture a shader samples: its descriptor's address is loaded into two constant registers
// (`offset`, `offset + 1`) when the shader is bound, like an attribute.
enum class TextureKind : uint8_t { Tex1D, Tex2D, Tex3D, Cube };
const char* to_string(TextureKind k);
int coordinate_width(TextureKind k);  // 1, 2, 3, 3

// Sampler state is part of the program (and so of the kernel cache key): kernels are
// specialised on it. Sizes and levels are read from the descriptor at run time.
struct TextureBinding {
    uint32_t texture = 0;  // frontend texture id
    std::string name;
    TextureKind kind = TextureKind::Tex2D;
    uint8_t channels = 4;
    uint8_t filter = 1;           // ir::Filter
    uint8_t format = 0;           // ir::TexelFormat
    uint8_t mip = 0;              // ir::MipFilter
    uint8_t wrap[3] = {0, 0, 0};  // ir::Wrap per axis
    int32_t offset = 0;           // constant register holding the descriptor address (2 registers)
};

struct Program {
    std::string name;
    int depth = 0;  // pipeline depth: 0 vertex, 1 fragment, ...
    Tier tier = Tier::Accurate;
    std::vector<Inst> insts;
    std::vector<Slot> inputs, outputs;
    std::vector<UniformBlock> uniforms;
    std::vector<TextureBinding> textures;
    std::vector<Type> vars;          // variables assigned under control flow (Load/Store)
    uint32_t loop_limit = 1u << 16;  // iterations per loop entry before lanes are forced out
    // Fragment programs fade out the octaves of fractal/turbulence above the pixel's footprint
    // (band_limit_octaves, run by the pipeline's link); false keeps the plain sum.
    bool band_limit = true;

    bool has_control_flow() const;
    int input_words() const;
    int output_words() const;
    int uniform_words() const;
    const Inst& operator[](ValueId v) const { return insts[v]; }
};

// Appends instructions to a Program, validating each one (throws smash::Error on misuse).
class Builder {
public:
    explicit Builder(Program& p) : p_(p) {}

    ValueId constant(Type t, std::array<float, 4> values);
    ValueId constant(float v, int width = 1) { return constant(Type::f32(width), {v, v, v, v}); }
    ValueId input(int input_index);  // reads Program::inputs[input_index]
    ValueId uniform(int offset, int width);
    ValueId construct(const std::vector<ValueId>& parts);
    ValueId swizzle(ValueId v, const std::vector<int>& comps);
    ValueId broadcast(ValueId scalar, int width);  // swizzle {0,0,..}; identity for width 1
    ValueId unary(Op op, ValueId a);
    ValueId binary(Op op, ValueId a, ValueId b);
    ValueId ternary(Op op, ValueId a, ValueId b, ValueId c);
    void output(int output_index, ValueId v);  // writes Program::outputs[output_index]
    int variable(Type t);                      // declares Program::vars[k], returns k
    ValueId load(int var);
    void store(int var, ValueId v);
    void marker(Op op, ValueId cond = no_value);  // If/Break/Continue take a bool condition

    // Low level: appends a fully formed instruction after checking it (see verify).
    ValueId append(Inst inst);
    Type type(ValueId v) const { return p_.insts[v].type; }

private:
    Program& p_;
};

// Computes the result type of an op from its operands, or throws smash::Error naming the op.
Type result_type(Op op, const Type* args, int nargs, int swizzle_width = 0);

}  // namespace smash::ir
