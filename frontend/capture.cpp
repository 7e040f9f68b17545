#include <atomic>

#include "capture_state.hpp"
#include "smash/error.hpp"
#include "smash/frontend/shader.hpp"

namespace smash::detail {

namespace {

thread_local ShaderState* t_current = nullptr;
std::atomic<uint64_t> g_next_serial{1};

Node& node_of(Capture& c, Handle h, const char* what) {
    if (h.shader != c.serial)
        throw Error("shader '" + c.shader + "': " + what + " uses a value " +
                    (h.shader == 0 ? std::string("made outside any shader")
                                   : std::string("from another shader (a register or expression captured earlier)")) +
                    "; values belong to the shader they were made in: recompute it inside this shader");
    return c.nodes[h.node];
}

Handle push(Capture& c, const Node& n) {
    c.nodes.push_back(n);
    return {c.serial, static_cast<NodeId>(c.nodes.size() - 1)};
}

}  // namespace

ShaderState*& current_state() { return t_current; }

uint64_t next_serial() { return g_next_serial++; }

bool capturing() { return t_current != nullptr && t_current->capture != nullptr; }

Capture& current_capture(const char* what) {
    if (!capturing())
        throw Error(std::string(what) + " used outside a shader: declare inputs, outputs and registers and write "
                                        "shader expressions between SmBeginShader(depth) and SmEndShader()");
    return *t_current->capture;
}

Handle make_node(ir::Op op, ir::Type type, std::initializer_list<Handle> args, const float* imm,
                 const uint8_t* swizzle) {
    Capture& c = current_capture(std::string(ir::op_name(op)).c_str());
    Node n;
    n.op = op;
    n.nargs = static_cast<uint8_t>(args.size());
    ir::Type types[4];
    int k = 0;
    for (Handle h : args) {
        types[k] = node_of(c, h, "an expression").type;
        n.args[k++] = h.node;
    }
    if (imm)
        for (int i = 0; i < 4; ++i) n.imm[i] = imm[i];
    if (swizzle)
        for (int i = 0; i < type.width; ++i) n.swz[i] = swizzle[i];
    n.type = op == ir::Op::Const ? type : ir::result_type(op, types, n.nargs, type.width);
    return push(c, n);
}

Handle make_constant(int width, const float* values) {
    float imm[4] = {0, 0, 0, 0};
    for (int i = 0; i < width; ++i) imm[i] = values[i];
    return make_node(ir::Op::Const, ir::Type::f32(width), {}, imm);
}

Handle make_swizzle(Handle v, int from_width, int n, const int* comps) {
    uint8_t swz[4] = {0, 0, 0, 0};
    for (int i = 0; i < n; ++i) {
        if (comps[i] < 0 || comps[i] >= from_width)
            throw Error("shader '" + current_capture("a swizzle").shader + "': swizzle component " +
                        std::to_string(comps[i]) + " of a " + std::to_string(from_width) +
                        "-component value does not exist (components are 0.." + std::to_string(from_width - 1) + ")");
        swz[i] = static_cast<uint8_t>(comps[i]);
    }
    return make_node(ir::Op::Swizzle, ir::Type{ir::Scalar::F32, static_cast<uint8_t>(n)}, {v}, nullptr, swz);
}

Handle make_broadcast(Handle v, int width) {
    Capture& c = current_capture("a value");
    const int w = node_of(c, v, "an expression").type.width;
    if (w == width) return v;
    SMASH_ASSERT(w == 1, "broadcast of a tuple");
    const int zeros[4] = {0, 0, 0, 0};
    return make_swizzle(v, 1, width, zeros);
}

SlotRef declare_slot(SlotKind kind, ir::Semantic semantic, int width, bool packed, const char* name,
                     const char* type_name) {
    const char* what = kind == SlotKind::Input ? "an SmInput" : kind == SlotKind::Output ? "an SmOutput" : "an SmReg";
    Capture& c = current_capture(what);
    const int words = packed ? 1 : width;
    int* total = kind == SlotKind::Input ? &c.input_words : kind == SlotKind::Output ? &c.output_words : nullptr;
    if (total) {
        if (*total + words > 255)
            throw Error("shader '" + c.shader + "': " + what + type_name + " would make the " +
                        (kind == SlotKind::Input ? "input" : "output") + " packet " + std::to_string(*total + words) +
                        " words long; packets hold at most 255 words: pack values (Param2us) or split the shader");
        *total += words;
    }
    const std::string n = name ? name
                               : std::string(kind == SlotKind::Input    ? "in"
                                             : kind == SlotKind::Output ? "out"
                                                                        : "r") +
                                     std::to_string(c.slots.size());
    c.slots.push_back({kind, semantic, width, packed, n, type_name});
    return {c.serial, static_cast<int>(c.slots.size() - 1)};
}

namespace {

int slot_index(Capture& c, SlotRef ref, const char* what) {
    if (ref.shader != c.serial)
        throw Error("shader '" + c.shader + "', statement " + std::to_string(c.stmts.size()) + ": " + what +
                    " a variable declared in another shader; each shader declares its own inputs, outputs and "
                    "registers");
    return ref.slot;
}

}  // namespace

Handle read_slot(SlotRef ref) {
    Capture& c = current_capture("a shader variable");
    const int slot = slot_index(c, ref, "reads");
    Node n;
    n.kind = Node::Kind::Read;
    n.type = ir::Type::f32(c.slots[slot].width);
    n.slot = slot;
    n.pos = static_cast<uint32_t>(c.stmts.size());
    return push(c, n);
}

void assign_slot(SlotRef ref, Handle value) {
    Capture& c = current_capture("an assignment");
    const Node& v = node_of(c, value, "an assignment");
    const int slot = slot_index(c, ref, "assigns");
    SMASH_ASSERT(v.type == ir::Type::f32(c.slots[slot].width), "assignment width checked at compile time");
    c.stmts.push_back({StmtKind::Assign, slot, value.node});
}

Handle read_attribute(uint32_t id, ir::MatrixForm form, int block_words, int first, int width) {
    Capture& c = current_capture("an attribute");
    if (id == 0) throw Error("shader '" + c.shader + "': an attribute that was moved from is used");
    Node n;
    n.kind = Node::Kind::Attribute;
    n.type = ir::Type::f32(width);
    n.attribute = id;
    n.form = form;
    n.block_words = static_cast<int16_t>(block_words);
    n.first = static_cast<int16_t>(first);
    return push(c, n);
}

Handle matrix_times_column(uint32_t id, ir::MatrixForm form, int rows, Handle v, int width, bool append_one) {
    Handle x = v;
    if (append_one) {
        const float one = 1.0f;
        x = make_node(ir::Op::Construct, {}, {v, make_constant(1, &one)});
    }
    const int w = width + (append_one ? 1 : 0);
    Handle dots[4];
    for (int r = 0; r < rows; ++r) dots[r] = make_node(ir::Op::Dot, {}, {read_attribute(id, form, 16, 4 * r, w), x});
    switch (rows) {
    case 3: return make_node(ir::Op::Construct, {}, {dots[0], dots[1], dots[2]});
    case 4: return make_node(ir::Op::Construct, {}, {dots[0], dots[1], dots[2], dots[3]});
    default: SMASH_ASSERT(false, "matrix products have 3 or 4 rows");
    }
}

}  // namespace smash::detail

namespace smash::detail {

const char* keyword_name(StmtKind k) {
    switch (k) {
    case StmtKind::Assign: return "an assignment";
    case StmtKind::If: return "SmIF";
    case StmtKind::ElseIf: return "SmELSEIF";
    case StmtKind::Else: return "SmELSE";
    case StmtKind::EndIf: return "SmENDIF";
    case StmtKind::While: return "SmWHILE";
    case StmtKind::EndWhile: return "SmENDWHILE";
    case StmtKind::Do: return "SmDO";
    case StmtKind::Until: return "SmUNTIL";
    case StmtKind::For: return "SmFOR";
    case StmtKind::ForLatch:
    case StmtKind::EndFor: return "SmENDFOR";
    case StmtKind::Break: return "SmBREAK";
    case StmtKind::Continue: return "SmCONTINUE";
    }
    return "?";
}

void record_control(StmtKind kind, Handle cond) {
    Capture& c = current_capture(keyword_name(kind));
    Stmt st;
    st.kind = kind;
    if (cond.shader != 0 || cond.node != 0) {
        const Node& n = node_of(c, cond, keyword_name(kind));
        SMASH_ASSERT(n.type == ir::Type::boolean(1), "conditions are 1-component bools (checked at compile time)");
        st.value = cond.node;
    }
    c.stmts.push_back(st);
}

void push_for_increment(std::function<void()> increment) {
    current_capture("SmFOR").for_increments.push_back(std::move(increment));
}

void pop_for_increment() {
    Capture& c = current_capture("SmENDFOR");
    if (c.for_increments.empty()) {
        // No open SmFOR: record the keyword anyway so that the parser reports it with its index.
        record_control(StmtKind::EndFor);
        return;
    }
    std::function<void()> increment = std::move(c.for_increments.back());
    c.for_increments.pop_back();
    record_control(StmtKind::ForLatch);
    increment();
    record_control(StmtKind::EndFor);
}

}  // namespace smash::detail
