#include <algorithm>

#include "rewrite.hpp"
#include "smash/ir/passes.hpp"

namespace smash::ir {

namespace {

// Attributes and textures only dead code read are not bound: their constant registers leave the
// table, the remaining blocks close up (in their order), and texture indices are renumbered.
void drop_unused_uniforms(Program& p) {
    struct Block {
        int32_t offset, words;
        int uniform = -1, texture = -1;  // which table entry
        bool used = false;
        int32_t new_offset = 0;
    };
    std::vector<Block> blocks;
    for (size_t u = 0; u < p.uniforms.size(); ++u)
        blocks.push_back({p.uniforms[u].offset, p.uniforms[u].words, int(u), -1});
    for (size_t t = 0; t < p.textures.size(); ++t) blocks.push_back({p.textures[t].offset, 2, -1, int(t)});
    std::sort(blocks.begin(), blocks.end(), [](const Block& a, const Block& b) { return a.offset < b.offset; });
    auto block_of = [&](int reg) -> Block* {
        for (Block& b : blocks)
            if (reg >= b.offset && reg < b.offset + b.words) return &b;
        return nullptr;
    };
    for (const Inst& i : p.insts) {
        if (i.op == Op::Uniform)
            if (Block* b = block_of(i.slot)) b->used = true;
        if (i.op == Op::Sample || i.op == Op::Lod)
            for (Block& b : blocks) b.used = b.used || b.texture == i.slot;
    }
    int32_t offset = 0;
    std::vector<int> texture_index(p.textures.size(), -1);
    std::vector<UniformBlock> uniforms;
    std::vector<TextureBinding> textures;
    for (Block& b : blocks) {
        if (!b.used) continue;
        b.new_offset = offset;
        offset += b.words;
        if (b.uniform >= 0) {
            uniforms.push_back(p.uniforms[b.uniform]);
            uniforms.back().offset = b.new_offset;
        } else {
            texture_index[b.texture] = static_cast<int>(textures.size());
            textures.push_back(p.textures[b.texture]);
            textures.back().offset = b.new_offset;
        }
    }
    for (Inst& i : p.insts) {
        if (i.op == Op::Uniform) {
            const Block* b = block_of(i.slot);
            i.slot += b->new_offset - b->offset;
        }
        if (i.op == Op::Sample || i.op == Op::Lod) i.slot = texture_index[i.slot];
    }
    p.uniforms = std::move(uniforms);
    p.textures = std::move(textures);
}

}  // namespace

// Roots: outputs, control markers, and stores to variables that something loads. Loads feeding
// stores inside loops make liveness cyclic only through variables, so one backward sweep after
// marking the loaded variables is enough.
void eliminate_dead_code(Program& p) {
    std::vector<bool> live(p.insts.size(), false), loaded(p.vars.size(), false);
    for (const Inst& i : p.insts)
        if (i.op == Op::Load) loaded[i.slot] = true;
    for (size_t v = p.insts.size(); v-- > 0;) {
        const Inst& i = p.insts[v];
        if (i.op == Op::Output || op_is_control(i.op) || (i.op == Op::Store && loaded[i.slot])) live[v] = true;
        if (live[v])
            for (int a = 0; a < i.nargs; ++a) live[i.args[a]] = true;
    }
    detail::Rewrite rw(p);
    for (ValueId v = 0; v < rw.old().size(); ++v)
        if (live[v]) rw.map(v, rw.emit(rw.remapped(v)));
    rw.finish();
    drop_unused_uniforms(p);
}

}  // namespace smash::ir
