// Internal: what a capture records (nodes, slots, statements) and the shader state around it.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "smash/frontend/capture.hpp"
#include "smash/ir/program.hpp"

namespace smash::detail {

struct Node {
    enum class Kind : uint8_t { Op, Read, Attribute };
    Kind kind = Kind::Op;
    ir::Op op = ir::Op::Const;
    ir::Type type;
    uint8_t nargs = 0;
    NodeId args[4] = {0, 0, 0, 0};
    float imm[4] = {0, 0, 0, 0};
    uint8_t swz[4] = {0, 0, 0, 0};
    int32_t slot = -1;  // Read: the variable
    uint32_t pos = 0;   // Read: statements recorded before the read
    uint32_t attribute = 0;
    ir::MatrixForm form = ir::MatrixForm::Plain;
    int16_t block_words = 0, first = 0;
};

struct SlotDecl {
    SlotKind kind;
    ir::Semantic semantic;
    int width;
    bool packed;
    std::string name;
    std::string type_name;
};

// A statement token: an assignment, or a control keyword (with its condition where it has one).
struct Stmt {
    StmtKind kind = StmtKind::Assign;
    int slot = -1;     // Assign
    NodeId value = 0;  // Assign: the value; If, ElseIf, While, Until, For: the condition
};

struct Capture {
    uint64_t serial = 0;
    std::string shader;  // for messages
    std::vector<Node> nodes;
    std::vector<SlotDecl> slots;
    std::vector<Stmt> stmts;
    int input_words = 0, output_words = 0;
    std::vector<std::function<void()>> for_increments;  // SmFOR's pending increments, innermost last
};

struct ShaderState {
    std::string name;
    int depth = 0;
    ir::Tier tier = ir::Tier::Accurate;
    std::unique_ptr<Capture> capture;  // while capturing
    ir::Program captured, program;
    uint32_t loop_limit = 1u << 16;
    bool complete = false;
};

// The shader being captured on this thread (capture.cpp).
ShaderState*& current_state();

// What the parser needs to bind a texture (texture.cpp).
ir::TextureBinding texture_binding(uint32_t id);

// The statements → SSA parser (parse.cpp).
ir::Program parse_capture(const Capture& c, const std::string& name, int depth, ir::Tier tier, uint32_t loop_limit);

// The process's attributes or textures by id (attribute.cpp, texture.cpp): ids count from 1 and
// are never reused, so a destroyed object's id finds nothing. Callers hold `mutex` for `entries`
// and `next_id`.
template <class Entry>
struct IdRegistry {
    std::mutex mutex;
    std::unordered_map<uint32_t, Entry> entries;
    uint32_t next_id = 1;
};

// The ids of a registry's entries named `name` (shader files bind by name).
template <class Entry>
std::vector<uint32_t> ids_named(IdRegistry<Entry>& r, const std::string& name) {
    std::lock_guard lock(r.mutex);
    std::vector<uint32_t> ids;
    for (const auto& [id, e] : r.entries)
        if (e.name == name) ids.push_back(id);
    return ids;
}

// Fills a uniform block with attribute `id`'s current value in `form` (attribute.cpp).
void attribute_load(uint32_t id, ir::MatrixForm form, float* out, int words, const std::string& shader);

}  // namespace smash::detail
