// SmShader::save / load: shader files, the paper's "precompiled shader programs". The program's
// bytes are ir::write_program's; this file binds its attribute and texture names.
#include <algorithm>

#include "capture_state.hpp"
#include "smash/atomic_file.hpp"
#include "smash/error.hpp"
#include "smash/frontend/attribute.hpp"
#include "smash/frontend/shader.hpp"
#include "smash/frontend/texture.hpp"
#include "smash/ir/serialize.hpp"
#include "smash/jit/cache.hpp"

namespace smash {

namespace {

constexpr size_t max_shader_file_bytes = 64u << 20;

// The names smash makes up for unnamed objects ("attribute#12", "texture#3"): they mean nothing
// to another program.
bool generated_name(const std::string& name, uint32_t id) {
    const std::string tail = "#" + std::to_string(id);
    return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
}

uint32_t resolve(const std::string& kind, const std::string& name, const std::vector<uint32_t>& found,
                 const std::vector<std::pair<std::string, uint32_t>>& given, const std::string& path) {
    for (const auto& [n, id] : given)
        if (n == name) return id;
    if (found.empty())
        throw NameError("shader file '" + path + "' uses " + kind + " '" + name + "', which this program does not have; create " +
                    "one of that name before loading the shader");
    if (found.size() > 1)
        throw NameError("shader file '" + path + "' uses " + kind + " '" + name + "', and this program has " +
                    std::to_string(found.size()) + " of that name; say which with SmBindings");
    return found[0];
}

std::string sampler_text(const ir::TextureBinding& t) {
    return std::string(ir::to_string(t.kind)) + ", " + std::to_string(t.channels) + " channel(s), filter " +
           std::to_string(t.filter) + ", format " + std::to_string(t.format) + ", MIP " + std::to_string(t.mip) +
           ", wrap " + std::to_string(t.wrap[0]) + std::to_string(t.wrap[1]) + std::to_string(t.wrap[2]);
}

}  // namespace

SmBindings& SmBindings::attribute(const std::string& name, const detail::AttributeBase& a) {
    return attribute_id(name, a.id());
}

SmBindings& SmBindings::texture(const std::string& name, const detail::TextureBase& t) { return texture_id(name, t.id()); }

SmBindings SmBindings::of(const SmShader& shader) {
    SmBindings b;
    for (const ir::UniformBlock& u : shader.program().uniforms) b.attribute_id(detail::attribute_name(u.attribute), u.attribute);
    for (const ir::TextureBinding& t : shader.program().textures) b.texture_id(detail::texture_binding(t.texture).name, t.texture);
    return b;
}

void SmShader::save(const std::string& path) const {
    if (!valid()) throw Error("save('" + path + "') on an empty SmShader; assign it from SmBeginShader(depth)");
    ir::Program p = specialized_program();
    for (ir::UniformBlock& b : p.uniforms) {
        b.name = detail::attribute_name(b.attribute);
        if (generated_name(b.name, b.attribute))
            throw NameError("shader '" + name() + "': save('" + path + "'): its attribute " + b.name +
                        " has no name, so a loading program could not bind it; name it where it is declared "
                        "(SmAttributeColor3f tint(\"tint\")) or with name()");
    }
    for (ir::TextureBinding& t : p.textures) {
        t.name = detail::texture_binding(t.texture).name;
        if (generated_name(t.name, t.texture))
            throw NameError("shader '" + name() + "': save('" + path + "'): its texture " + t.name +
                        " has no name, so a loading program could not bind it; name it where it is declared");
    }
    // The native kernels this process made of it travel along: a loading process on the same
    // machine and build links them instead of compiling (jit::offer_kernel_entries).
    write_file_atomically(path, ir::write_program(p, jit::kernel_entries(p.name)), "shader file");
}

SmShader SmShader::load(const std::string& path, const SmBindings& bindings) {
    std::vector<std::string> kernels;
    ir::Program p = ir::read_program(read_file(path, "shader file", max_shader_file_bytes), path, &kernels);
    for (ir::UniformBlock& b : p.uniforms) {
        b.attribute = resolve("attribute", b.name, detail::attribute_find(b.name), bindings.attributes(), path);
        const int words = detail::attribute_words(b.attribute);
        if (words != b.words)
            throw NameError("shader file '" + path + "' uses attribute '" + b.name + "' as " + std::to_string(b.words) +
                        " word(s) (" + ir::to_string(b.form) + "), but this program's has " + std::to_string(words));
    }
    for (ir::TextureBinding& t : p.textures) {
        t.texture = resolve("texture", t.name, detail::texture_find(t.name), bindings.textures(), path);
        // The kernel is specialised on the sampler state and reads the texels in the saved format.
        ir::TextureBinding here = detail::texture_binding(t.texture);
        here.offset = t.offset;
        if (sampler_text(here) != sampler_text(t))
            throw NameError("shader file '" + path + "' samples texture '" + t.name + "' as " + sampler_text(t) +
                        ", but this program's is " + sampler_text(here) + "; give it the same sampler");
    }
    jit::offer_kernel_entries(kernels);
    auto s = std::make_shared<detail::ShaderState>();
    s->name = p.name;
    s->depth = p.depth;
    s->tier = p.tier;
    s->loop_limit = p.loop_limit;
    s->captured = p;
    s->program = std::move(p);
    s->complete = true;
    return SmShader(s);
}

}  // namespace smash
