// The recording layer under the DSL: the per-thread shader being captured, its expression nodes
// and its statement tokens. The Sm* types call these functions; users never need to.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>

#include "smash/ir/program.hpp"

namespace smash::detail {

using NodeId = uint32_t;

// A reference to an expression node of one shader capture. Values hold handles, never pointers,
// so a value that outlives its shader is harmless until it is used (then it is an error).
struct Handle {
    uint64_t shader = 0;  // serial of the capture that owns the node (0: none)
    NodeId node = 0;
};

enum class SlotKind : uint8_t { Input, Output, Register };

// The statement tokens a shader records, parsed at SmEndShader().
enum class StmtKind : uint8_t {
    Assign,
    If,
    ElseIf,
    Else,
    EndIf,
    While,
    EndWhile,
    Do,
    Until,
    For,
    ForLatch,
    EndFor,
    Break,
    Continue
};
const char* keyword_name(StmtKind k);

// The capture on this thread; throws smash::Error naming `what` when there is none.
struct Capture;
Capture& current_capture(const char* what);
bool capturing();

// Expression nodes. Operands must belong to the current capture (checked).
Handle make_node(ir::Op op, ir::Type type, std::initializer_list<Handle> args, const float* imm = nullptr,
                 const uint8_t* swizzle = nullptr);
Handle make_constant(int width, const float* values);
Handle make_swizzle(Handle v, int from_width, int n, const int* comps);
// Broadcasts a 1-component value to `width` components (identity for width 1).
Handle make_broadcast(Handle v, int width);

// A variable of one shader capture.
struct SlotRef {
    uint64_t shader = 0;
    int slot = -1;
};

// Variables: declare (inputs and outputs in packet order), read, assign. Using a variable in a
// shader other than its own is an error.
SlotRef declare_slot(SlotKind kind, ir::Semantic semantic, int width, bool packed, const char* name,
                     const char* type_name);
Handle read_slot(SlotRef slot);
void assign_slot(SlotRef slot, Handle value);

// Records a control keyword; `cond` must be a 1-component bool (If, ElseIf, While, Until, For).
void record_control(StmtKind kind, Handle cond = {});
// SmFOR / SmENDFOR: the increment runs (and records its statements) at SmENDFOR.
void push_for_increment(std::function<void()> increment);
void pop_for_increment();

// Attributes: a read of constant registers holding attribute `id` in matrix `form`, `width`
// registers from `first` inside its block (block size `block_words`).
Handle read_attribute(uint32_t id, ir::MatrixForm form, int block_words, int first, int width);

// A matrix attribute (4x4 block, row-major, in `form`) times a column vector: the first `rows`
// rows, each dotted with v (extended by a 1 when `append_one`: a 3-component point).
Handle matrix_times_column(uint32_t id, ir::MatrixForm form, int rows, Handle v, int width, bool append_one);

}  // namespace smash::detail
