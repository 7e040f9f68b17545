// Shader files' bindings: the names save() writes of a shader's attributes and textures, and the
// objects of this program a loaded file binds to by name (SmShader::save / load themselves, which
// carry native kernels, are with ShaderKernel: kernel/shader_file.cpp).
#include <algorithm>

#include "capture_state.hpp"
#include "smash/error.hpp"
#include "smash/frontend/attribute.hpp"
#include "smash/frontend/shader.hpp"
#include "smash/frontend/texture.hpp"

namespace smash {

namespace {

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
        throw NameError("shader file '" + path + "' uses " + kind + " '" + name +
                        "', which this program does not have; create " + "one of that name before loading the shader");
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

SmBindings& SmBindings::texture(const std::string& name, const detail::TextureBase& t) {
    return texture_id(name, t.id());
}

SmBindings SmBindings::of(const SmShader& shader) {
    SmBindings b;
    for (const ir::UniformBlock& u : shader.program().uniforms)
        b.attribute_id(detail::attribute_name(u.attribute), u.attribute);
    for (const ir::TextureBinding& t : shader.program().textures)
        b.texture_id(detail::texture_binding(t.texture).name, t.texture);
    return b;
}

ir::Program detail::shader_file_program(const SmShader& shader, const std::string& path) {
    if (!shader.valid()) throw Error("save('" + path + "') on an empty SmShader; assign it from SmBeginShader(depth)");
    ir::Program p = shader.specialized_program();
    for (ir::UniformBlock& b : p.uniforms) {
        b.name = detail::attribute_name(b.attribute);
        if (generated_name(b.name, b.attribute))
            throw NameError("shader '" + shader.name() + "': save('" + path + "'): its attribute " + b.name +
                            " has no name, so a loading program could not bind it; name it where it is declared "
                            "(SmAttributeColor3f tint(\"tint\")) or with name()");
    }
    for (ir::TextureBinding& t : p.textures) {
        t.name = detail::texture_binding(t.texture).name;
        if (generated_name(t.name, t.texture))
            throw NameError("shader '" + shader.name() + "': save('" + path + "'): its texture " + t.name +
                            " has no name, so a loading program could not bind it; name it where it is declared");
    }
    return p;
}

SmShader detail::shader_from_file(ir::Program p, const SmBindings& bindings, const std::string& path) {
    for (ir::UniformBlock& b : p.uniforms) {
        b.attribute = resolve("attribute", b.name, detail::attribute_find(b.name), bindings.attributes(), path);
        const int words = detail::attribute_words(b.attribute);
        if (words != b.words)
            throw NameError("shader file '" + path + "' uses attribute '" + b.name + "' as " + std::to_string(b.words) +
                            " word(s) (" + ir::to_string(b.form) + "), but this program's has " +
                            std::to_string(words));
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
