#include <cstring>
#include <unordered_map>

#include "rewrite.hpp"
#include "smash/ir/passes.hpp"

namespace smash::ir {

namespace {

struct InstHash {
    size_t operator()(const Inst& i) const {
        size_t h = static_cast<size_t>(i.op) * 0x9e3779b97f4a7c15ull ^ i.type.width ^ (i.slot << 8);
        for (int a = 0; a < i.nargs; ++a) h = (h ^ i.args[a]) * 0x100000001b3ull;
        uint32_t bits[4];
        std::memcpy(bits, i.imm.data(), sizeof bits);
        for (uint32_t b : bits) h = (h ^ b) * 0x100000001b3ull;
        for (uint8_t s : i.swz) h = (h ^ s) * 0x100000001b3ull;
        return h;
    }
};

}  // namespace

// Pure instructions, inputs, uniforms and texture reads merge with an identical earlier one if that one's region
// encloses this one: scopes open at If/Else/Loop and their entries vanish when the region closes,
// so a merged value always dominates its uses. A latch also starts a scope of its own: lanes that
// continued reach it without running the rest of the body, so a value the body defines does not
// dominate the latch part (merging the increment's `1` into a body `1` after a continue left the
// continuing lanes adding a stale value). Loads never merge (a store may come between).
void eliminate_common_subexpressions(Program& p) {
    detail::Rewrite rw(p);
    std::unordered_map<Inst, ValueId, InstHash> seen;
    std::vector<std::vector<Inst>> scopes(1);
    auto close_scope = [&] {
        for (const Inst& k : scopes.back()) seen.erase(k);
        scopes.pop_back();
    };
    for (ValueId v = 0; v < rw.old().size(); ++v) {
        const Inst i = rw.remapped(v);
        const bool mergeable =
            op_is_pure(i.op) || i.op == Op::Input || i.op == Op::Uniform || i.op == Op::Sample || i.op == Op::Lod;
        if (!mergeable) {
            rw.map(v, rw.emit(i));
            if (i.op == Op::Else || i.op == Op::EndIf || i.op == Op::EndLoop || i.op == Op::Latch) close_scope();
            if (i.op == Op::If || i.op == Op::Else || i.op == Op::Loop || i.op == Op::Latch) scopes.emplace_back();
            continue;
        }
        auto [it, fresh] = seen.try_emplace(i, no_value);
        if (fresh) {
            it->second = rw.emit(i);
            scopes.back().push_back(i);
        }
        rw.map(v, it->second);
    }
    rw.finish();
}

}  // namespace smash::ir
