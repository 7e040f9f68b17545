// Internal: what the C shader API keeps per shader handle (the values and variables made while it
// was captured, its open control tokens) and the lookups its calls share (sm_shader.cpp).
#pragma once

#include <memory>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "smash/frontend/shader.hpp"
#include "smash/frontend/value.hpp"
#include "smash/frontend/variable.hpp"

namespace smash::capi {

// A handle's meaning inside its shader: an expression node, or a declared variable (read anew each
// time it is used, as a C++ variable is).
struct Value {
    bool variable = false;
    detail::Handle node;   // values
    detail::SlotRef slot;  // variables
    detail::SlotKind storage = detail::SlotKind::Register;
    SmKind kind = SmKind::Param;
    int width = 1;
    bool boolean = false;  // a condition (comparisons, logic)
};

// An open control token, for the C calls' own balance checks (better messages than the parser's).
struct Open {
    enum Kind : uint8_t { If, While, Do, For } kind;
    bool else_seen = false;  // If
    bool stepped = false;    // For: smForStep seen (the increment is being recorded)
};

struct CShader {
    unsigned handle = 0;
    std::string name;
    SmShader shader;
    bool capturing = false;
    bool failed = false;  // smEndShader's parse failed: no program
    std::thread::id thread;
    std::unordered_map<unsigned, Value> values;  // while capturing
    std::vector<unsigned> handles;               // every value handle made, for smDeleteShader
    std::vector<Open> open;
};

// An operand as the ops use it: a node of the current capture (variables already read).
struct Operand {
    detail::Handle node;
    SmKind kind;
    int width;
    bool boolean;
};

// The shader captured on this thread by the C calls; throws Coded{SM_INVALID_OPERATION} naming
// `call` when there is none.
CShader& capturing(const char* call);
// "shader 'name': call" for messages.
std::string where(const CShader& s, const std::string& call);
// The value or variable `handle` of shader `s`; throws Coded naming the call, the operand and the
// fix for a handle of another shader, a shader handle, or none at all. No side effect.
const Value& lookup(CShader& s, unsigned handle, const std::string& call, int operand);
// Records a read of a variable (as using a C++ variable does) or returns a value's node.
Operand materialize(const Value& v);
// A new handle for a node of shader `s`.
unsigned add_value(CShader& s, detail::Handle node, SmKind kind, int width, bool boolean);
unsigned add_variable(CShader& s, detail::SlotRef slot, detail::SlotKind storage, SmKind kind, int width);

const char* kind_name(SmKind k);

}  // namespace smash::capi
