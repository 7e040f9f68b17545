// link_stages: the steps from two captured programs to the two a rasterizing pipeline runs.
#include "smash/ir/link.hpp"

#include <algorithm>
#include <set>
#include <string>

#include "passes/drop_outputs.hpp"
#include "passes/specialize_constants.hpp"
#include "smash/error.hpp"
#include "smash/ir/passes.hpp"
#include "smash/ir/verify.hpp"

namespace smash::ir {

namespace {

// Does every write of output word `out` copy input word `in` unchanged?
bool passes_through(const Program& p, int out, int in) {
    bool written = false;
    for (const Inst& inst : p.insts) {
        if (inst.op != Op::Output || inst.slot != out) continue;
        written = true;
        const Inst& v = p[inst.args[0]];
        if (v.op != Op::Input || v.slot != in || v.packed != inst.packed) return false;
    }
    return written;
}

// The stages' interface: where the position, depth and colour are. Throws for two that do not fit.
void check_interface(const Program& vs, const Program& fs, LinkedStages& l) {
    if (vs.outputs.empty() || vs.outputs.back().width != 4 || vs.outputs.back().packed)
        throw Error("vertex shader '" + vs.name +
                    "': the last output must be the homogeneous position (SmOutputPoint4f); "
                    "the rasterizer reads it from the end of the packet");
    l.vertex_out_words = vs.output_words();
    l.interp_words = l.vertex_out_words - 4;
    const int nin = int(fs.inputs.size());
    if (nin < 2 || !fs.inputs[nin - 1].packed || fs.inputs[nin - 2].width != 1 || fs.inputs[nin - 2].packed)
        throw Error("fragment shader '" + fs.name +
                    "': its last two inputs must be the fragment depth (SmInputParam1f) "
                    "and position (SmInputParam2us), after the interpolated vertex outputs");
    if (fs.input_words() - 2 != l.interp_words)
        throw Error("fragment shader '" + fs.name + "' takes " + std::to_string(fs.input_words() - 2) +
                    " interpolated words but vertex shader '" + vs.name + "' sends " + std::to_string(l.interp_words) +
                    " (its outputs without the position); declare matching inputs in the same order");
    l.depth_in = l.interp_words;
    l.pos_in = l.interp_words + 1;
    if (fs.outputs.empty() || fs.outputs[0].packed || (fs.outputs[0].width != 3 && fs.outputs[0].width != 4))
        throw Error("fragment shader '" + fs.name +
                    "': its first output must be the colour (SmOutputColor3f or Color4f)");
    l.color_out = fs.outputs[0].word;
    l.color_width = fs.outputs[0].width;
    for (size_t i = 1; i < fs.outputs.size(); ++i) {
        if (fs.outputs[i].packed && l.pos_out < 0) l.pos_out = fs.outputs[i].word;
        if (!fs.outputs[i].packed && fs.outputs[i].width == 1 && l.depth_out < 0) l.depth_out = fs.outputs[i].word;
    }
}

// Whether every derivative input analytic_derivatives added is of an interpolated word (the
// rasterizer has planes for those only).
bool derivatives_interpolated(const Program& analytic, const Program& fs, int interp_words) {
    return std::all_of(analytic.inputs.begin(), analytic.inputs.end(), [&](const Slot& s) {
        return s.derivative_of < 0 || fs.inputs[size_t(s.derivative_of)].word < interp_words;
    });
}

}  // namespace

Program specialize(const Program& p, const std::vector<ConstantBlock>& constants) {
    Program q = p;
    if (specialize_constants(q, constants)) optimize(q);
    return q;
}

Program specialize_stage(const Program& p, const std::vector<ConstantBlock>& constants, Stage stage) {
    Program q = specialize(p, constants);
    // Band limiting asks for derivatives of the octaves' points: before analytic_derivatives.
    const bool limited = stage == Stage::Fragment && band_limit_octaves(q);
    if (expand_octaves(q) || limited) optimize(q);
    return q;
}

LinkedStages link_stages(const Program& vertex, const Program& fragment, const LinkOptions& options) {
    LinkedStages l;
    // 1. Specialise: the attributes marked constant folded in, the octaves for each unit.
    const Program vs = specialize_stage(vertex, options.vertex_constants, Stage::Vertex);
    const Program fs = specialize_stage(fragment, options.fragment_constants, Stage::Fragment);
    check_interface(vs, fs, l);
    const bool depth_same = l.depth_out < 0 || passes_through(fs, l.depth_out, l.depth_in);
    l.pos_passthrough = l.pos_out < 0 || passes_through(fs, l.pos_out, l.pos_in);
    l.early_z = depth_same && l.pos_passthrough;
    for (const Inst& inst : fs.insts) l.quads |= inst.op == Op::DerivX || inst.op == Op::DerivY;

    // 2. Derivatives of interpolated inputs from the planes: exact, and no helper lanes to shade.
    // Optimised here, not with the rest: the words the fragment program reads (step 3) are those
    // of the optimised program.
    Program analytic = fs;
    const bool use_analytic = l.quads && options.analytic_derivatives && analytic_derivatives(analytic) &&
                              derivatives_interpolated(analytic, fs, l.interp_words);
    if (use_analytic) optimize(analytic);
    Program fp = use_analytic ? std::move(analytic) : fs;
    if (use_analytic) l.quads = false;

    // 3. Drop the outputs nobody reads. The words the fragment program reads, and those its
    // derivatives are taken of:
    std::vector<bool> read(fp.input_words(), false);
    for (const Inst& inst : fp.insts)
        if (inst.op == Op::Input)
            for (int w = 0; w < (inst.packed ? 1 : inst.type.width); ++w)
                if (inst.slot + w < int(read.size())) read[inst.slot + w] = true;
    for (const Slot& s : fp.inputs)
        if (s.derivative_of >= 0)
            for (int w = 0; w < s.width; ++w) read[fs.inputs[size_t(s.derivative_of)].word + w] = true;
    for (int w = 0; w < l.interp_words; ++w)
        if (read[w]) l.interp.push_back(w);
    for (const Slot& s : fp.inputs)
        if (s.derivative_of >= 0)
            for (int w = 0; w < s.width; ++w) {
                const int src = fs.inputs[size_t(s.derivative_of)].word + w;
                const int attr = int(std::find(l.interp.begin(), l.interp.end(), src) - l.interp.begin());
                l.derivatives.push_back({s.word + w, attr, s.derivative_axis});
            }
    // Vertex outputs no fragment word reads are neither computed nor interpolated.
    std::set<int> unread_vertex;
    int dropped = 0;
    for (size_t i = 0; i + 1 < vs.outputs.size(); ++i) {
        const Slot& s = vs.outputs[i];
        bool used = false;
        for (int w = s.word; w < s.word + s.words(); ++w) used = used || read[w];
        if (!used) unread_vertex.insert(s.word), dropped += s.words();
    }
    std::vector<int> moved(l.vertex_out_words);
    for (int w = 0; w < l.vertex_out_words; ++w) moved[w] = w;
    l.vertex = vs;
    if (!unread_vertex.empty()) {
        // 4. Optimise what is left (dead-code elimination removes what only the dropped outputs
        // needed). Should that fail, the full program still gives the right picture; only the
        // saving is lost.
        try {
            Program trimmed = vs;
            std::vector<int> m = drop_outputs(trimmed, unread_vertex);
            optimize(trimmed);
            l.vertex = std::move(trimmed);
            moved = std::move(m);
            l.vertex_out_words = l.vertex.output_words();
            l.skipped_words = dropped;
        } catch (const Error&) {}
    }
    for (int w : l.interp) l.interp_src.push_back(moved[w]);
    // With depth and position passing through, the compositor takes both from the rasterizer: the
    // fragment program does not store them (nor unpack and repack the position).
    std::set<int> unread_fragment;
    if (l.early_z)
        for (int w : {l.depth_out, l.pos_out})
            if (w >= 0) unread_fragment.insert(w);
    if (!unread_fragment.empty()) {
        const std::vector<int> out_moved = drop_outputs(fp, unread_fragment);
        optimize(fp);
        l.color_out = out_moved[size_t(l.color_out)];
        l.depth_out = l.pos_out = -1;
    }
    l.fragment = std::move(fp);

    // 5. Verify what the kernels are compiled from.
    verify(l.vertex);
    verify(l.fragment);
    return l;
}

}  // namespace smash::ir
