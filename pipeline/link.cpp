// Shader programs down the chain and the link of the bound stages into the kernels the units run:
// the programs from ir::link_stages (and ir::specialize_stage for the vertex units before the
// last), compiled by compile_kernels.
#include "smash/ir/link.hpp"
#include "context_impl.hpp"
#include "smash/error.hpp"
#include "smash/kernel/shader_kernel.hpp"

namespace smash::pipeline::detail {

namespace {

std::string unit_name(int depth, int vertex_units) {
    return depth < vertex_units ? "vertex unit " + std::to_string(depth)
                                : "the fragment unit (depth " + std::to_string(depth) + ")";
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
    // Every program starts from what SmShader::compile compiles: attributes marked constant
    // folded in (a shader file holds the same program, so its frames are the same too).
    ir::LinkOptions link_options;
    link_options.vertex_constants = smash::detail::constant_blocks(shaders[size_t(nv - 1)].program());
    link_options.fragment_constants = smash::detail::constant_blocks(shaders[size_t(nv)].program());
    link_options.analytic_derivatives = options.analytic_derivatives;
    ir::LinkedStages linked =
        ir::link_stages(shaders[size_t(nv - 1)].program(), shaders[size_t(nv)].program(), link_options);
    l->vertex_in_words = shaders[0].program().input_words();
    l->vertex_out_words = linked.vertex_out_words;
    l->interp_words = linked.interp_words;
    l->interp = std::move(linked.interp);
    l->interp_src = std::move(linked.interp_src);
    l->depth_in = linked.depth_in;
    l->pos_in = linked.pos_in;
    l->color_out = linked.color_out;
    l->color_width = linked.color_width;
    l->depth_out = linked.depth_out;
    l->pos_out = linked.pos_out;
    l->early_z = linked.early_z;
    l->quads = linked.quads;
    for (const ir::LinkedDerivative& d : linked.derivatives) l->derivatives.push_back({d.word, d.attr, d.axis});
    l->pos_passthrough = linked.pos_passthrough;
    l->skipped_words = linked.skipped_words;
    // The programs the units run, then all their kernels compiled at once (in parallel threads).
    std::vector<ir::Program> programs;
    for (int d = 0; d + 1 < nv; ++d)
        programs.push_back(ir::specialize_stage(shaders[size_t(d)].program(),
                                                smash::detail::constant_blocks(shaders[size_t(d)].program()),
                                                ir::Stage::Vertex));
    programs.push_back(std::move(linked.vertex));
    programs.push_back(std::move(linked.fragment));
    std::vector<const ir::Program*> pointers;
    for (const ir::Program& p : programs) pointers.push_back(&p);
    std::vector<ShaderKernel> kernels = compile_kernels(pointers, jit_options);
    for (int d = 0; d < nv; ++d) l->vertex_kernels.push_back(std::move(kernels[size_t(d)]));
    l->fragment = std::make_shared<ShaderKernel>(std::move(kernels.back()));
    return *links.emplace(key, std::move(l)).first->second;
}

}  // namespace smash::pipeline::detail
