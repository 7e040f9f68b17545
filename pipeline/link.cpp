// Shader programs down the chain and the link of vertex and fragment programs: which vertex
// outputs the fragment shader reads (the others are neither computed nor interpolated) and
// whether depth passes through unchanged (then the depth test runs before shading).
#include <algorithm>
#include <set>

#include "context_impl.hpp"
#include "smash/error.hpp"
#include "smash/ir/passes.hpp"
#include "smash/jit/kernel.hpp"

namespace smash::pipeline::detail {

namespace {

std::string unit_name(int depth, int vertex_units) {
    return depth < vertex_units ? "vertex unit " + std::to_string(depth) : "the fragment unit (depth " + std::to_string(depth) + ")";
}

// Does every write of output word `out` copy input word `in` unchanged?
bool passes_through(const ir::Program& p, int out, int in) {
    bool written = false;
    for (const ir::Inst& inst : p.insts) {
        if (inst.op != ir::Op::Output || inst.slot != out) continue;
        written = true;
        const ir::Inst& v = p[inst.args[0]];
        if (v.op != ir::Op::Input || v.slot != in || v.packed != inst.packed) return false;
    }
    return written;
}

// Removes the Output statements of the words in `drop`, renumbering the operands after them (no
// instruction uses an Output's value, so every operand survives).
void remove_stores(ir::Program& q, const std::set<int>& drop) {
    std::vector<ir::ValueId> renumbered(q.insts.size(), ir::no_value);
    std::vector<ir::Inst> kept;
    kept.reserve(q.insts.size());
    for (size_t v = 0; v < q.insts.size(); ++v) {
        ir::Inst inst = q.insts[v];
        if (inst.op == ir::Op::Output && drop.count(inst.slot)) continue;
        for (int a = 0; a < inst.nargs; ++a) inst.args[a] = renumbered[inst.args[a]];
        renumbered[v] = ir::ValueId(kept.size());
        kept.push_back(inst);
    }
    q.insts = std::move(kept);
}

// A program without the outputs in `drop` (first words) and what only they needed; the
// remaining outputs close up. `moved[w]` is old word w's new word (-1 if dropped).
ir::Program without_outputs(const ir::Program& p, const std::set<int>& drop, std::vector<int>& moved) {
    ir::Program q = p;
    moved.assign(p.output_words(), -1);
    q.outputs.clear();
    int word = 0;
    for (const ir::Slot& s : p.outputs) {
        if (drop.count(s.word)) continue;
        ir::Slot t = s;
        t.word = word;
        for (int w = 0; w < s.words(); ++w) moved[s.word + w] = word + w;
        word += s.words();
        q.outputs.push_back(t);
    }
    remove_stores(q, drop);
    for (ir::Inst& inst : q.insts)
        if (inst.op == ir::Op::Output) inst.slot = moved[inst.slot];
    ir::optimize(q);
    return q;
}

// Kernels compiled quickly for a first draw give way to their optimised builds between draws (the
// same results bit for bit, so a frame does not depend on when the swap happens).
void upgrade_kernels(Link& l) {
    for (ShaderKernel& k : l.vertex_kernels) k.upgrade();
    if (l.fragment) l.fragment->upgrade();
}

}  // namespace

void ContextImpl::send_program(int depth, const SmShader& shader) {
    const int units = options.vertex_units + 1;
    if (depth >= units)
        throw Error("shader '" + shader.name() + "' has depth " + std::to_string(depth) +
                    " but this pipeline has shading units at depths 0.." + std::to_string(units - 1) +
                    "; build the context with more vertex units (ContextOptions::vertex_units)");
    const uint32_t handle = programs.add(shader);
    const std::vector<Packet> left = chain.send(Packet(PacketType::Program, {handle}, uint8_t(depth), true));
    for (const Packet& p : left)
        if (p.type() == PacketType::Program)
            throw Error("shader '" + shader.name() + "': its program packet left the pipeline without loading");
    sent[depth] = shader.state().get();
}

// A binding made with SmBindShader since this context last looked reaches it; one made with
// Context::bind stays until then (another context's bind does not reach this one).
void ContextImpl::sync_programs() {
    for (int d = 0; d <= options.vertex_units; ++d) {
        uint64_t version = 0;
        const SmShader s = bound_shader(d, &version);
        if (version == seen_binding[d]) continue;
        seen_binding[d] = version;
        if (s.valid() && s.state().get() != sent[d]) send_program(d, s);
    }
}

Link& ContextImpl::link() {
    sync_programs();
    const int nv = options.vertex_units;
    std::vector<const void*> key;
    std::vector<SmShader> shaders;
    for (int d = 0; d <= nv; ++d) {
        const SmShader& s = unit_copies[d][0]->program();
        if (!s.valid())
            throw Error("draw without a shader at depth " + std::to_string(d) + " (" + unit_name(d, nv) +
                        "): capture one with SmBeginShader(" + std::to_string(d) + ") and bind it with SmBindShader");
        key.push_back(s.state().get());
        shaders.push_back(s);
    }
    auto it = links.find(key);
    if (it != links.end()) {
        upgrade_kernels(*it->second);
        return *it->second;
    }
    jit::Options jit_options;
    jit_options.optimization = options.optimization;
    jit_options.width = options.simd_width;  // resolved by the context: never 0

    auto l = std::make_unique<Link>();
    l->shaders = shaders;
    for (int d = 0; d + 1 < nv; ++d)
        if (shaders[d].program().output_words() != shaders[d + 1].program().input_words())
            throw Error("shader '" + shaders[d + 1].name() + "' on vertex unit " + std::to_string(d + 1) + " takes " +
                        std::to_string(shaders[d + 1].program().input_words()) + " words but shader '" +
                        shaders[d].name() + "' before it sends " + std::to_string(shaders[d].program().output_words()));
    // Every variant below starts from what SmShader::compile compiles: attributes marked constant
    // folded in (a shader file holds the same program, so its frames are the same too).
    // Fractal and turbulence octaves: band-limited by the pixel's footprint in the fragment
    // program (SmShader::set_band_limit), written out as the plain ops everywhere else.
    auto unit_program = [&](int d) {
        ir::Program p = shaders[size_t(d)].specialized_program();
        const bool limited = d == nv && ir::band_limit_octaves(p);
        if (ir::expand_octaves(p) || limited) ir::optimize(p);
        return p;
    };
    const ir::Program vs = unit_program(nv - 1);
    const ir::Program fs = unit_program(nv);
    if (vs.outputs.empty() || vs.outputs.back().width != 4 || vs.outputs.back().packed)
        throw Error("vertex shader '" + vs.name + "': the last output must be the homogeneous position (SmOutputPoint4f); "
                    "the rasterizer reads it from the end of the packet");
    l->vertex_in_words = shaders[0].program().input_words();
    l->vertex_out_words = vs.output_words();
    l->interp_words = l->vertex_out_words - 4;
    const int nin = int(fs.inputs.size());
    if (nin < 2 || !fs.inputs[nin - 1].packed || fs.inputs[nin - 2].width != 1 || fs.inputs[nin - 2].packed)
        throw Error("fragment shader '" + fs.name + "': its last two inputs must be the fragment depth (SmInputParam1f) "
                    "and position (SmInputParam2us), after the interpolated vertex outputs");
    if (fs.input_words() - 2 != l->interp_words)
        throw Error("fragment shader '" + fs.name + "' takes " + std::to_string(fs.input_words() - 2) +
                    " interpolated words but vertex shader '" + vs.name + "' sends " + std::to_string(l->interp_words) +
                    " (its outputs without the position); declare matching inputs in the same order");
    l->depth_in = l->interp_words;
    l->pos_in = l->interp_words + 1;
    if (fs.outputs.empty() || fs.outputs[0].packed || (fs.outputs[0].width != 3 && fs.outputs[0].width != 4))
        throw Error("fragment shader '" + fs.name + "': its first output must be the colour (SmOutputColor3f or Color4f)");
    l->color_out = fs.outputs[0].word;
    l->color_width = fs.outputs[0].width;
    for (size_t i = 1; i < fs.outputs.size(); ++i) {
        if (fs.outputs[i].packed && l->pos_out < 0) l->pos_out = fs.outputs[i].word;
        if (!fs.outputs[i].packed && fs.outputs[i].width == 1 && l->depth_out < 0) l->depth_out = fs.outputs[i].word;
    }
    const bool depth_same = l->depth_out < 0 || passes_through(fs, l->depth_out, l->depth_in);
    l->pos_passthrough = l->pos_out < 0 || passes_through(fs, l->pos_out, l->pos_in);
    l->early_z = depth_same && l->pos_passthrough;

    for (const ir::Inst& inst : fs.insts) l->quads |= inst.op == ir::Op::DerivX || inst.op == ir::Op::DerivY;
    // Derivatives of interpolated inputs from the planes: exact, and no helper lanes to shade.
    ir::Program analytic = fs;
    const bool use_analytic = l->quads && options.analytic_derivatives && ir::analytic_derivatives(analytic) &&
                              std::all_of(analytic.inputs.begin(), analytic.inputs.end(), [&](const ir::Slot& s) {
                                  return s.derivative_of < 0 || fs.inputs[size_t(s.derivative_of)].word < l->interp_words;
                              });
    if (use_analytic) ir::optimize(analytic);
    const ir::Program& fp = use_analytic ? analytic : fs;
    // The words the fragment shader reads, and those its derivatives are taken of.
    std::vector<bool> read(fp.input_words(), false);
    for (const ir::Inst& inst : fp.insts)
        if (inst.op == ir::Op::Input)
            for (int w = 0; w < (inst.packed ? 1 : inst.type.width); ++w)
                if (inst.slot + w < int(read.size())) read[inst.slot + w] = true;
    for (const ir::Slot& s : fp.inputs)
        if (s.derivative_of >= 0)
            for (int w = 0; w < s.width; ++w) read[fs.inputs[size_t(s.derivative_of)].word + w] = true;
    for (int w = 0; w < l->interp_words; ++w)
        if (read[w]) l->interp.push_back(w);
    for (const ir::Slot& s : fp.inputs)
        if (s.derivative_of >= 0)
            for (int w = 0; w < s.width; ++w) {
                const int src = fs.inputs[size_t(s.derivative_of)].word + w;
                const int attr = int(std::find(l->interp.begin(), l->interp.end(), src) - l->interp.begin());
                l->derivatives.push_back({s.word + w, attr, s.derivative_axis});
            }

    // Vertex outputs no fragment shader word reads are not computed: drop them from the program.
    std::set<int> drop;
    int dropped = 0;
    for (size_t i = 0; i + 1 < vs.outputs.size(); ++i) {
        const ir::Slot& s = vs.outputs[i];
        bool used = false;
        for (int w = s.word; w < s.word + s.words(); ++w) used = used || read[w];
        if (!used) drop.insert(s.word), dropped += s.words();
    }
    // The programs the units run, then all their kernels compiled at once (in parallel threads).
    std::vector<ir::Program> programs;
    for (int d = 0; d + 1 < nv; ++d) programs.push_back(unit_program(d));
    bool trimmed = false;
    std::vector<int> moved(l->vertex_out_words);
    for (int w = 0; w < l->vertex_out_words; ++w) moved[w] = w;
    if (!drop.empty()) {
        try {
            programs.push_back(without_outputs(vs, drop, moved));
            l->vertex_out_words = programs.back().output_words();
            trimmed = true;
        } catch (const Error&) {
            // The full program still gives the right picture; only the saving is lost.
            for (int w = 0; w < l->vertex_out_words; ++w) moved[w] = w;
        }
    }
    if (!trimmed) programs.push_back(vs);
    l->skipped_words = trimmed ? dropped : 0;
    for (int w : l->interp) l->interp_src.push_back(moved[w]);
    // With depth and position passing through, the compositor takes both from the rasterizer: the
    // kernel does not store them (nor unpack and repack the position).
    std::set<int> unread;
    if (l->early_z)
        for (int w : {l->depth_out, l->pos_out})
            if (w >= 0) unread.insert(w);
    if (use_analytic) l->quads = false;
    if (use_analytic || !unread.empty()) {
        std::vector<int> out_moved;
        programs.push_back(unread.empty() ? analytic : without_outputs(fp, unread, out_moved));
        if (!unread.empty()) {
            l->color_out = out_moved[l->color_out];
            l->depth_out = l->pos_out = -1;
        }
    } else {
        programs.push_back(fs);
    }
    std::vector<const ir::Program*> pointers;
    for (const ir::Program& p : programs) pointers.push_back(&p);
    std::vector<std::shared_ptr<const jit::Kernel>> kernels = jit::compile_all(pointers, jit_options);
    for (int d = 0; d < nv; ++d) l->vertex_kernels.emplace_back(std::move(kernels[size_t(d)]), programs[size_t(d)]);
    l->fragment = std::make_shared<ShaderKernel>(std::move(kernels.back()), programs.back());
    return *links.emplace(key, std::move(l)).first->second;
}

}  // namespace smash::pipeline::detail
