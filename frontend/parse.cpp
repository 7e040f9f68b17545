#include <map>
#include <utility>

#include "capture_state.hpp"
#include "smash/error.hpp"
#include "smash/frontend/attribute.hpp"
#include "smash/ir/verify.hpp"

namespace smash::detail {

namespace {

// The recursive-descent parser over a capture's statement tokens. Expressions arrive as DAGs
// (C++ parsed them); statements and control keywords arrive in order and are checked here.
//
// Variables assigned only at the top level stay SSA values. A variable assigned anywhere under
// control flow becomes an IR variable (Load/Store), so the backends merge values across branches
// and iterations by masking. A read resolves to the variable's value when the read was made
// (its position in the token stream).
class Parser {
public:
    Parser(const Capture& c, ir::Program& p) : c_(c), p_(p), b_(p), memo_(c.nodes.size()) {}

    void run() {
        layout();
        find_variables();
        // Initial values: inputs read the packet; outputs and registers start at zero.
        for (size_t s = 0; s < c_.slots.size(); ++s) {
            const SlotDecl& d = c_.slots[s];
            const ir::ValueId init =
                d.kind == SlotKind::Input ? b_.input(layout_index_[s]) : b_.constant(0.0f, d.width);
            history_[s].push_back({0, init});
            if (var_[s] >= 0) b_.store(var_[s], init);
        }
        regions_.push_back(next_region_++);
        open_[regions_.back()] = true;
        pos_ = 0;
        parse_block(Until::End);
        for (size_t s = 0; s < c_.slots.size(); ++s)
            if (c_.slots[s].kind == SlotKind::Output) b_.output(layout_index_[s], current(static_cast<int>(s)));
    }

private:
    enum class Until { End, EndIf, EndWhile, Until, EndFor };

    [[noreturn]] void fail(size_t index, const std::string& what) const {
        throw Error("shader '" + c_.shader + "', statement " + std::to_string(index) + ": " + what);
    }

    void layout() {
        layout_index_.assign(c_.slots.size(), -1);
        int in_word = 0, out_word = 0;
        for (size_t s = 0; s < c_.slots.size(); ++s) {
            const SlotDecl& d = c_.slots[s];
            if (d.kind == SlotKind::Register) continue;
            ir::Slot slot{d.name, d.semantic, static_cast<uint8_t>(d.width), d.packed, 0};
            auto& list = d.kind == SlotKind::Input ? p_.inputs : p_.outputs;
            int& word = d.kind == SlotKind::Input ? in_word : out_word;
            slot.word = word;
            word += slot.words();
            layout_index_[s] = static_cast<int>(list.size());
            list.push_back(slot);
        }
        history_.resize(c_.slots.size());
        last_assign_.assign(c_.slots.size(), -1);
    }

    // Slots assigned inside any control construct become IR variables.
    void find_variables() {
        var_.assign(c_.slots.size(), -1);
        int depth = 0;
        for (const Stmt& st : c_.stmts) {
            switch (st.kind) {
            case StmtKind::If:
            case StmtKind::While:
            case StmtKind::Do:
            case StmtKind::For: ++depth; break;
            case StmtKind::EndIf:
            case StmtKind::EndWhile:
            case StmtKind::Until:
            case StmtKind::EndFor: --depth; break;
            case StmtKind::Assign:
                if (depth > 0 && var_[st.slot] < 0) var_[st.slot] = b_.variable(ir::Type::f32(c_.slots[st.slot].width));
                break;
            default: break;
            }
        }
    }

    // Parses statements until the token that closes `until`; returns that token's kind (consumed).
    StmtKind parse_block(Until until) {
        while (pos_ < c_.stmts.size()) {
            const size_t at = pos_;
            const Stmt& st = c_.stmts[pos_++];
            switch (st.kind) {
            case StmtKind::Assign: assign(at, st); break;
            case StmtKind::If: parse_if(at, st); break;
            case StmtKind::While: parse_while(at, st); break;
            case StmtKind::Do: parse_do(at); break;
            case StmtKind::For: parse_for(at, st); break;
            case StmtKind::Break:
            case StmtKind::Continue:
                if (loops_ == 0)
                    fail(at, std::string(keyword_name(st.kind)) +
                                 "() outside a loop; use it inside SmWHILE, SmDO or SmFOR");
                b_.marker(st.kind == StmtKind::Break ? ir::Op::Break : ir::Op::Continue,
                          b_.constant(ir::Type::boolean(1), {1, 1, 1, 1}));
                break;
            case StmtKind::ElseIf:
            case StmtKind::Else:
            case StmtKind::EndIf:
                if (until != Until::EndIf) mismatch(at, st.kind, until);
                --pos_;  // parse_if handles it
                return st.kind;
            case StmtKind::EndWhile:
                if (until != Until::EndWhile) mismatch(at, st.kind, until);
                return st.kind;
            case StmtKind::Until:
                if (until != Until::Until) mismatch(at, st.kind, until);
                --pos_;
                return st.kind;
            case StmtKind::ForLatch:
            case StmtKind::EndFor:
                if (until != Until::EndFor) mismatch(at, st.kind, until);
                --pos_;
                return st.kind;
            }
        }
        if (until != Until::End)
            fail(c_.stmts.size(), std::string("SmEndShader() while ") + opener(until) +
                                      " is still open; close it with " + closer(until));
        return StmtKind::Assign;
    }

    static const char* opener(Until u) {
        switch (u) {
        case Until::EndIf: return "an SmIF";
        case Until::EndWhile: return "an SmWHILE";
        case Until::Until: return "an SmDO";
        case Until::EndFor: return "an SmFOR";
        default: return "nothing";
        }
    }
    static const char* closer(Until u) {
        switch (u) {
        case Until::EndIf: return "SmENDIF()";
        case Until::EndWhile: return "SmENDWHILE()";
        case Until::Until: return "SmUNTIL(cond)";
        case Until::EndFor: return "SmENDFOR()";
        default: return "SmEndShader()";
        }
    }
    [[noreturn]] void mismatch(size_t at, StmtKind got, Until until) const {
        const std::string k = keyword_name(got);
        if (until == Until::End) fail(at, k + "() without a matching opening keyword");
        fail(at, k + "() inside " + opener(until) + ", which must be closed first with " + closer(until));
    }

    void open_region() {
        regions_.push_back(next_region_++);
        open_[regions_.back()] = true;
    }
    void close_region() {
        open_[regions_.back()] = false;
        regions_.pop_back();
    }

    ir::ValueId condition(size_t at, const Stmt& st) {
        (void)at;
        return lower(st.value);
    }

    void parse_if(size_t at, const Stmt& st) {
        b_.marker(ir::Op::If, condition(at, st));
        open_region();
        int nested = 0;  // each SmELSEIF opens an if inside the else-part
        bool seen_else = false;
        for (;;) {
            parse_block(Until::EndIf);
            const size_t k = pos_;
            const Stmt& t = c_.stmts[pos_++];
            if (t.kind == StmtKind::EndIf) break;
            if (seen_else) fail(k, std::string(keyword_name(t.kind)) + "() after SmELSE() in the same SmIF");
            close_region();
            b_.marker(ir::Op::Else);
            open_region();
            if (t.kind == StmtKind::ElseIf) {
                b_.marker(ir::Op::If, condition(k, t));
                open_region();
                ++nested;
            } else {
                seen_else = true;
            }
        }
        for (int i = 0; i <= nested; ++i) {
            close_region();
            b_.marker(ir::Op::EndIf);
        }
    }

    void begin_loop() {
        b_.marker(ir::Op::Loop);
        open_region();
        ++loops_;
    }
    void end_loop() {
        --loops_;
        close_region();
        b_.marker(ir::Op::EndLoop);
    }
    ir::ValueId negate(ir::ValueId c) { return b_.unary(ir::Op::Not, c); }
    // Lanes that continued reach the latch without running the rest of the body, so nothing the
    // body computed may be reused after it: the latch part is a region of its own.
    void latch() {
        close_region();
        b_.marker(ir::Op::Latch);
        open_region();
    }

    void parse_while(size_t at, const Stmt& st) {
        begin_loop();
        b_.marker(ir::Op::Break, negate(condition(at, st)));
        parse_block(Until::EndWhile);
        latch();
        end_loop();
    }

    void parse_do(size_t at) {
        (void)at;
        begin_loop();
        parse_block(Until::Until);
        const size_t k = pos_;
        const Stmt& t = c_.stmts[pos_++];
        latch();
        b_.marker(ir::Op::Break, condition(k, t));
        end_loop();
    }

    void parse_for(size_t at, const Stmt& st) {
        begin_loop();
        b_.marker(ir::Op::Break, negate(condition(at, st)));
        parse_block(Until::EndFor);
        const size_t k = pos_;
        if (c_.stmts[pos_++].kind != StmtKind::ForLatch) fail(k, "SmENDFOR() without its increment");
        latch();
        parse_block(Until::EndFor);  // the increment's statements
        ++pos_;                      // EndFor
        end_loop();
    }

    void assign(size_t at, const Stmt& st) {
        const ir::ValueId v = lower(st.value);
        history_[st.slot].push_back({static_cast<uint32_t>(at + 1), v});
        last_assign_[st.slot] = static_cast<int>(at);
        if (var_[st.slot] >= 0) b_.store(var_[st.slot], v);
    }

    ir::ValueId current(int slot) {
        if (var_[slot] >= 0) return b_.load(var_[slot]);
        return history_[slot].back().second;
    }

    // The value a read saw: the slot's value after the statements recorded before the read.
    ir::ValueId resolve(const Node& n) {
        if (last_assign_[n.slot] < static_cast<int>(n.pos)) return current(n.slot);
        if (var_[n.slot] >= 0)
            fail(pos_ - 1, "a value read from '" + c_.slots[n.slot].name + "' before statement " +
                               std::to_string(last_assign_[n.slot]) +
                               " changed it under control flow is used here; copy the value into an SmReg first");
        const auto& h = history_[n.slot];
        for (size_t i = h.size(); i-- > 0;)
            if (h[i].first <= n.pos) return h[i].second;
        SMASH_ASSERT(false, "a read before the initial value");
    }

    // The texture's binding index, made on first use with two registers for its descriptor.
    int texture_slot(uint32_t id) {
        for (size_t t = 0; t < p_.textures.size(); ++t)
            if (p_.textures[t].texture == id) return static_cast<int>(t);
        ir::TextureBinding b = texture_binding(id);
        b.offset = p_.uniform_words();
        p_.textures.push_back(b);
        return static_cast<int>(p_.textures.size() - 1);
    }

    ir::ValueId uniform_block(const Node& n) {
        auto key = std::make_pair(n.attribute, n.form);
        auto it = blocks_.find(key);
        if (it != blocks_.end()) return it->second;
        ir::UniformBlock blk;
        blk.attribute = n.attribute;
        blk.form = n.form;
        blk.offset = p_.uniform_words();
        blk.words = n.block_words;
        blk.name = attribute_name(n.attribute);
        p_.uniforms.push_back(blk);
        return blocks_[key] = blk.offset;
    }

    // Lowers an expression node. A node lowered inside a region that has closed since is lowered
    // again: its first instructions do not dominate this use.
    ir::ValueId lower(NodeId id) {
        Memo& m = memo_[id];
        if (m.value != ir::no_value && open_[m.region]) return m.value;
        const Node& n = c_.nodes[id];
        ir::ValueId v;
        switch (n.kind) {
        case Node::Kind::Read: return resolve(n);  // not memoised: a Load belongs to the point of use
        case Node::Kind::Attribute: v = b_.uniform(static_cast<int>(uniform_block(n)) + n.first, n.type.width); break;
        default: {
            ir::Inst i;
            i.op = n.op;
            i.type = n.type;
            i.nargs = n.nargs;
            for (int a = 0; a < n.nargs; ++a) i.args[a] = lower(n.args[a]);
            for (int k = 0; k < 4; ++k) i.imm[k] = n.imm[k], i.swz[k] = n.swz[k];
            if (n.op == ir::Op::Sample || n.op == ir::Op::Lod) i.slot = texture_slot(n.attribute);
            if ((n.op == ir::Op::DerivX || n.op == ir::Op::DerivY) && regions_.size() > 1)
                fail(pos_ - 1, "a MIP-mapped texture lookup (it takes screen-space derivatives) is used under control "
                               "flow; do the lookup before the SmIF/SmWHILE/SmFOR, or use a texture without MIP maps");
            v = b_.append(i);
        }
        }
        memo_[id] = {v, regions_.back()};
        return v;
    }

    struct Memo {
        ir::ValueId value = ir::no_value;
        int region = 0;
    };

    const Capture& c_;
    ir::Program& p_;
    ir::Builder b_;
    std::vector<Memo> memo_;
    std::vector<int> layout_index_, var_, last_assign_;
    std::vector<std::vector<std::pair<uint32_t, ir::ValueId>>> history_;
    std::map<std::pair<uint32_t, ir::MatrixForm>, ir::ValueId> blocks_;
    std::vector<int> regions_;
    std::map<int, bool> open_;
    int next_region_ = 0;
    int loops_ = 0;
    size_t pos_ = 0;
};

}  // namespace

ir::Program parse_capture(const Capture& c, const std::string& name, int depth, ir::Tier tier, uint32_t loop_limit) {
    ir::Program p;
    p.name = name;
    p.depth = depth;
    p.tier = tier;
    p.loop_limit = loop_limit;
    Parser(c, p).run();
    ir::verify(p);
    return p;
}

}  // namespace smash::detail
