#include "drop_outputs.hpp"

namespace smash::ir {

std::vector<int> drop_outputs(Program& p, const std::set<int>& words) {
    std::vector<int> moved(p.output_words(), -1);
    std::vector<Slot> kept_outputs;
    int word = 0;
    for (const Slot& s : p.outputs) {
        if (words.count(s.word)) continue;
        Slot t = s;
        t.word = word;
        for (int w = 0; w < s.words(); ++w) moved[s.word + w] = word + w;
        word += s.words();
        kept_outputs.push_back(t);
    }
    p.outputs = std::move(kept_outputs);
    // No instruction uses an Output's value, so every operand survives the renumbering.
    std::vector<ValueId> renumbered(p.insts.size(), no_value);
    std::vector<Inst> kept;
    kept.reserve(p.insts.size());
    for (size_t v = 0; v < p.insts.size(); ++v) {
        Inst inst = p.insts[v];
        if (inst.op == Op::Output && words.count(inst.slot)) continue;
        for (int a = 0; a < inst.nargs; ++a) inst.args[a] = renumbered[inst.args[a]];
        if (inst.op == Op::Output) inst.slot = moved[inst.slot];
        renumbered[v] = ValueId(kept.size());
        kept.push_back(inst);
    }
    p.insts = std::move(kept);
    return moved;
}

}  // namespace smash::ir
