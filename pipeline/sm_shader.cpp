// The C shader API's shaders and statements: begin/end, handles, declarations, assignments,
// control tokens, bind, shader files. The calls record through the frontend's capture layer
// (smash/frontend/capture.hpp), as the C++ DSL's types do, so both give the same IR. The value
// calls (constants, ops, attributes, textures) are in sm_shader_values.cpp.
#include <algorithm>
#include <mutex>

#include "sm_guard.hpp"
#include "sm_objects.hpp"
#include "sm_shader_state.hpp"

namespace smash::capi {

namespace {

// Shaders and the owner of every value handle, process-wide: a handle used in the wrong shader
// (or a shader handle used as a value) is named in the message instead of being taken for another.
struct Registry {
    std::mutex mutex;
    std::unordered_map<unsigned, std::shared_ptr<CShader>> shaders;
    std::unordered_map<unsigned, unsigned> owner;  // value handle -> shader handle
    unsigned next = 1;
};

Registry& registry() {
    static Registry r;
    return r;
}

thread_local std::shared_ptr<CShader> t_capture;

unsigned next_handle(Registry& r) {
    if (r.next == 0)
        throw Coded{SM_INVALID_OPERATION, "the shader API has used all 2^32 - 1 handles this process can make"};
    return r.next++;
}

// A finished shader for `call`: not being captured, with a program.
std::shared_ptr<CShader> complete_shader(unsigned handle, const char* call) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.shaders.find(handle);
    if (it == r.shaders.end())
        throw Coded{SM_INVALID_VALUE, std::string(call) + "(" + std::to_string(handle) + "): " +
                                          (r.owner.count(handle) ? "that is a value handle, not a shader handle"
                                                                 : "not a shader handle (never made, or deleted)")};
    const CShader& s = *it->second;
    if (s.capturing) throw Coded{SM_INVALID_OPERATION, where(s, call) + " before smEndShader; finish the shader first"};
    if (s.failed)
        throw Coded{SM_SHADER_ERROR,
                    where(s, call) + ": its smEndShader failed, so it has no program; define it again"};
    return it->second;
}

std::string type_name(SmKind k, int width, bool packed) {
    return packed ? "Param2us" : kind_name(k) + std::to_string(width) + "f";
}

// The condition of a control token: a 1-component comparison (C++: SmCond<1>).
detail::Handle condition(CShader& s, unsigned handle, const char* call) {
    const Value& v = lookup(s, handle, call, 1);
    if (!v.boolean || v.width != 1)
        throw Coded{SM_INVALID_TYPE, where(s, call) + ": the condition is a " + std::to_string(v.width) +
                                         "-component " +
                                         (v.boolean ? "condition" : std::string(kind_name(v.kind)) + " value") +
                                         "; conditions are 1-component comparisons (smOp2(SM_OP_LT, a, b, &c) ...)"};
    return materialize(v).node;
}

Open& innermost(CShader& s, Open::Kind kind, const char* call, const char* opener) {
    if (s.open.empty() || s.open.back().kind != kind)
        throw Coded{SM_INVALID_OPERATION,
                    where(s, call) + " without a matching " + opener +
                        (s.open.empty() ? "" : " (the innermost open construct is another one: close it first)")};
    return s.open.back();
}

int control(const char* call, detail::StmtKind kind, unsigned cond = 0) {
    return guard(SM_SHADER_ERROR, [&] {
        using K = detail::StmtKind;
        CShader& s = capturing(call);
        detail::Handle c;
        if (kind == K::If || kind == K::ElseIf || kind == K::While || kind == K::Until || kind == K::For)
            c = condition(s, cond, call);
        switch (kind) {
        case K::If: s.open.push_back({Open::If}); break;
        case K::ElseIf:
        case K::Else: {
            Open& o = innermost(s, Open::If, call, "smIf");
            if (o.else_seen)
                throw Coded{SM_INVALID_OPERATION, where(s, call) + " after smElse; end the smIf with smEndIf first"};
            o.else_seen = kind == K::Else;
            break;
        }
        case K::EndIf: innermost(s, Open::If, call, "smIf"), s.open.pop_back(); break;
        case K::While: s.open.push_back({Open::While}); break;
        case K::EndWhile: innermost(s, Open::While, call, "smWhile"), s.open.pop_back(); break;
        case K::Do: s.open.push_back({Open::Do}); break;
        case K::Until: innermost(s, Open::Do, call, "smDo"), s.open.pop_back(); break;
        case K::For: s.open.push_back({Open::For}); break;
        case K::ForLatch: {
            Open& o = innermost(s, Open::For, call, "smFor");
            if (o.stepped)
                throw Coded{SM_INVALID_OPERATION,
                            where(s, call) + " twice in one smFor; the increment follows the first"};
            o.stepped = true;
            break;
        }
        case K::EndFor: {
            Open& o = innermost(s, Open::For, call, "smFor");
            // No smForStep: an empty increment, as SmENDFOR records one.
            if (!o.stepped) detail::record_control(K::ForLatch);
            s.open.pop_back();
            break;
        }
        case K::Break:
        case K::Continue: {
            auto loop = std::find_if(s.open.rbegin(), s.open.rend(), [](const Open& o) { return o.kind != Open::If; });
            if (loop == s.open.rend())
                throw Coded{SM_INVALID_OPERATION,
                            where(s, call) + " outside a loop; use it inside smWhile, smDo or smFor"};
            if (loop->kind == Open::For && loop->stepped)
                throw Coded{SM_INVALID_OPERATION,
                            where(s, call) + " in an smFor's increment (after smForStep); put it in the body"};
            break;
        }
        case K::Assign: break;
        }
        detail::record_control(kind, c);
    });
}

const char* open_name(Open::Kind k) {
    return k == Open::If      ? "smIf (close it with smEndIf)"
           : k == Open::While ? "smWhile (close it with smEndWhile)"
           : k == Open::Do    ? "smDo (close it with smUntil)"
                              : "smFor (close it with smEndFor)";
}

}  // namespace

const char* kind_name(SmKind k) {
    static const char* names[] = {"Param", "Point", "Vector", "Normal", "Color", "TexCoord"};
    return names[static_cast<int>(k)];
}

std::string where(const CShader& s, const std::string& call) { return "shader '" + s.name + "': " + call; }

CShader& capturing(const char* call) {
    if (!t_capture)
        throw Coded{SM_INVALID_OPERATION,
                    std::string(call) +
                        " outside a shader: call it between smBeginShader(depth, name, &shader) and smEndShader()"};
    return *t_capture;
}

const Value& lookup(CShader& s, unsigned handle, const std::string& call, int operand) {
    auto it = s.values.find(handle);
    if (it != s.values.end()) return it->second;
    const std::string which =
        where(s, call) + ": operand " + std::to_string(operand) + " (" + std::to_string(handle) + ") ";
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    if (r.shaders.count(handle)) throw Coded{SM_INVALID_VALUE, which + "is a shader handle, not a value"};
    auto owner = r.owner.find(handle);
    if (owner != r.owner.end()) {
        auto other = r.shaders.find(owner->second);
        throw Coded{SM_INVALID_OPERATION,
                    which + "belongs to shader '" + (other != r.shaders.end() ? other->second->name : "?") +
                        "'; values and variables belong to the shader they were made in: make it again in this shader"};
    }
    throw Coded{SM_INVALID_VALUE, which + "is not a value or variable handle (0, never made, or of a deleted shader)"};
}

Operand materialize(const Value& v) {
    if (v.variable) return {detail::read_slot(v.slot), v.kind, v.width, false};
    return {v.node, v.kind, v.width, v.boolean};
}

namespace {
unsigned add(CShader& s, const Value& v) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    const unsigned h = next_handle(r);
    r.owner[h] = s.handle;
    s.values[h] = v;
    s.handles.push_back(h);
    return h;
}
}  // namespace

unsigned add_value(CShader& s, detail::Handle node, SmKind kind, int width, bool boolean) {
    Value v;
    v.node = node, v.kind = kind, v.width = width, v.boolean = boolean;
    return add(s, v);
}

unsigned add_variable(CShader& s, detail::SlotRef slot, detail::SlotKind storage, SmKind kind, int width) {
    Value v;
    v.variable = true, v.slot = slot, v.storage = storage, v.kind = kind, v.width = width;
    return add(s, v);
}

}  // namespace smash::capi

using namespace smash;
using namespace smash::capi;
using K = smash::detail::StmtKind;

extern "C" {

int smBeginShader(int depth, const char* name, unsigned* shader) {
    return guard(SM_INVALID_OPERATION, [&] {
        if (!shader) throw Coded{SM_INVALID_VALUE, "smBeginShader with a null result pointer"};
        if (t_capture)
            throw Coded{SM_INVALID_OPERATION, "smBeginShader inside shader '" + t_capture->name +
                                                  "': shaders do not nest; call smEndShader() first"};
        if (depth < 0 || depth > 255)
            throw Coded{SM_INVALID_VALUE, "smBeginShader(" + std::to_string(depth) +
                                              "): the depth is 0 (vertex unit), 1 (fragment unit) .. 255"};
        auto s = std::make_shared<CShader>();
        {
            Registry& r = registry();
            std::lock_guard lock(r.mutex);
            s->handle = next_handle(r);
        }
        s->name = name ? name : "shader" + std::to_string(s->handle);
        s->shader = SmBeginShader(depth, s->name.c_str());  // throws while a C++ shader is being captured
        s->capturing = true;
        s->thread = std::this_thread::get_id();
        {
            Registry& r = registry();
            std::lock_guard lock(r.mutex);
            r.shaders[s->handle] = s;
        }
        t_capture = s;
        *shader = s->handle;
    });
}

int smEndShader(void) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing("smEndShader");
        if (!s.open.empty())
            throw Coded{SM_INVALID_OPERATION, where(s, "smEndShader") + " with " + open_name(s.open.back().kind) +
                                                  " still open; the shader stays open until it is closed"};
        std::shared_ptr<CShader> keep = std::move(t_capture);
        t_capture.reset();
        keep->capturing = false;
        keep->values.clear();
        try {
            SmEndShader();
        } catch (...) {
            keep->failed = true;  // the capture is over either way (SmEndShader ends it first)
            throw;
        }
    });
}

int smDeleteShader(unsigned shader) {
    return guard(SM_INVALID_VALUE, [&] {
        std::shared_ptr<CShader> s;
        {
            Registry& r = registry();
            std::lock_guard lock(r.mutex);
            auto it = r.shaders.find(shader);
            if (it == r.shaders.end())
                throw Coded{SM_INVALID_VALUE, "smDeleteShader(" + std::to_string(shader) +
                                                  "): not a shader handle (never made, or deleted)"};
            s = it->second;
            if (s->capturing && s->thread != std::this_thread::get_id())
                throw Coded{SM_INVALID_OPERATION,
                            where(*s, "smDeleteShader") +
                                " while another thread captures it; delete it there or after smEndShader"};
            for (unsigned h : s->handles) r.owner.erase(h);
            r.shaders.erase(it);
        }
        if (s->capturing) {
            // Abandons the capture: ending it is the only way out of the frontend's capture state.
            t_capture.reset();
            try {
                SmEndShader();
            } catch (const Error&) {}
        }
    });
}

int smBindShader(unsigned shader) {
    return guard(SM_SHADER_ERROR, [&] { SmBindShader(complete_shader(shader, "smBindShader")->shader); });
}

int smSaveShader(unsigned shader, const char* path) {
    return guard(SM_IO_ERROR, [&] {
        auto s = complete_shader(shader, "smSaveShader");
        if (!path) throw Coded{SM_INVALID_VALUE, where(*s, "smSaveShader") + " with a null path"};
        s->shader.save(path);
    });
}

int smLoadShader(const char* path, unsigned* shader) {
    return guard(SM_IO_ERROR, [&] {
        if (!path || !shader) throw Coded{SM_INVALID_VALUE, "smLoadShader with a null pointer"};
        auto s = std::make_shared<CShader>();
        s->shader = SmShader::load(path);
        s->name = s->shader.name();
        Registry& r = registry();
        std::lock_guard lock(r.mutex);
        s->handle = next_handle(r);
        r.shaders[s->handle] = s;
        *shader = s->handle;
    });
}

int smGetShaderText(unsigned shader, char* buffer, size_t size, size_t* length) {
    return guard(SM_INVALID_VALUE, [&] {
        auto s = complete_shader(shader, "smGetShaderText");
        const std::string text = s->shader.dump();
        if (length) *length = text.size();
        if (!buffer && length) return;  // a size query
        if (!buffer || size <= text.size())
            throw Coded{SM_INVALID_VALUE, where(*s, "smGetShaderText") + ": the buffer holds " + std::to_string(size) +
                                              " bytes, the text needs " + std::to_string(text.size() + 1) +
                                              " (pass NULL to get the length)"};
        std::copy(text.begin(), text.end(), buffer);
        buffer[text.size()] = '\0';
    });
}

int smDeclare(unsigned storage, unsigned semantic, int components, const char* name, unsigned* variable) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing("smDeclare");
        const std::string call = "smDeclare";
        if (!variable) throw Coded{SM_INVALID_VALUE, where(s, call) + " with a null result pointer"};
        if (storage < SM_INPUT || storage > SM_REGISTER)
            throw Coded{SM_INVALID_ENUM,
                        where(s, call) + ": the storage kind must be SM_INPUT, SM_OUTPUT or SM_REGISTER"};
        const auto slot_kind = static_cast<detail::SlotKind>(storage - SM_INPUT);
        const bool packed = semantic == SM_PARAM2US;
        SmKind kind = SmKind::Param;
        if (!packed && !kind_of_semantic(semantic, kind))
            throw Coded{SM_INVALID_ENUM, where(s, call) +
                                             ": the semantic must be SM_PARAM, SM_POINT, SM_VECTOR, SM_NORMAL, "
                                             "SM_COLOR, SM_TEXCOORD or SM_PARAM2US"};
        if (components < 1 || components > 4)
            throw Coded{SM_INVALID_VALUE,
                        where(s, call) + ": " + std::to_string(components) + " components; variables have 1 to 4"};
        if (packed && (components != 2 || slot_kind == detail::SlotKind::Register))
            throw Coded{
                SM_INVALID_VALUE,
                where(s, call) + ": SM_PARAM2US packs 2 components into one packet word, for inputs and outputs only"};
        const std::string type = type_name(kind, components, packed);
        const detail::SlotRef slot =
            detail::declare_slot(slot_kind, detail::semantic_of(kind), components, packed, name, type.c_str());
        *variable = add_variable(s, slot, slot_kind, kind, components);
    });
}

int smAssign(unsigned variable, unsigned value) {
    return guard(SM_SHADER_ERROR, [&] {
        CShader& s = capturing("smAssign");
        const Value& var = lookup(s, variable, "smAssign", 1);
        if (!var.variable)
            throw Coded{SM_INVALID_VALUE,
                        where(s, "smAssign") + ": operand 1 is a value; assign to a variable (smDeclare)"};
        const Value& v = lookup(s, value, "smAssign", 2);
        if (v.boolean || (v.width != var.width && v.width != 1))
            throw Coded{SM_INVALID_TYPE,
                        where(s, "smAssign") + ": a " + std::to_string(v.width) + "-component " +
                            (v.boolean ? "condition" : "value") + " assigned to a " + std::to_string(var.width) +
                            "-component variable; use a swizzle (smSwizzle) or build a tuple (smConstruct)"};
        const int width = var.width;
        const detail::SlotRef slot = var.slot;
        detail::assign_slot(slot, detail::make_broadcast(materialize(v).node, width));
    });
}

int smIf(unsigned condition) { return control("smIf", K::If, condition); }
int smElseIf(unsigned condition) { return control("smElseIf", K::ElseIf, condition); }
int smElse(void) { return control("smElse", K::Else); }
int smEndIf(void) { return control("smEndIf", K::EndIf); }
int smWhile(unsigned condition) { return control("smWhile", K::While, condition); }
int smEndWhile(void) { return control("smEndWhile", K::EndWhile); }
int smDo(void) { return control("smDo", K::Do); }
int smUntil(unsigned condition) { return control("smUntil", K::Until, condition); }
int smFor(unsigned condition) { return control("smFor", K::For, condition); }
int smForStep(void) { return control("smForStep", K::ForLatch); }
int smEndFor(void) { return control("smEndFor", K::EndFor); }
int smBreak(void) { return control("smBreak", K::Break); }
int smContinue(void) { return control("smContinue", K::Continue); }

}  // extern "C"
