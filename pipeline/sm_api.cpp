// The C API: each sm* call forwards to the current context's C++ method and turns exceptions
// into error codes plus a per-thread message.
#include <algorithm>
#include <new>
#include <string>

#include "context_impl.hpp"
#include "sm_guard.hpp"
#include "smash/error.hpp"
#include "smash/pipeline/context.hpp"
#include "smash/sm.h"

struct SmContext {
    smash::pipeline::Context context;
    explicit SmContext(const smash::pipeline::ContextOptions& o) : context(o) {}
};

namespace {

using smash::pipeline::Context;

thread_local SmContext* t_current = nullptr;
using smash::capi::Coded;
using smash::capi::guard;

Context& current(const char* call) {
    if (!t_current)
        throw Coded{SM_INVALID_OPERATION,
                    std::string(call) + " without a current context: call smCreateContext and smMakeCurrent"};
    return t_current->context;
}

smash::pipeline::Primitive primitive(unsigned mode, const char* call) {
    switch (mode) {
    case SM_TRIANGLES: return smash::pipeline::Primitive::Triangles;
    case SM_TRIANGLE_STRIP: return smash::pipeline::Primitive::TriangleStrip;
    case SM_TRIANGLE_FAN: return smash::pipeline::Primitive::TriangleFan;
    default:
        throw Coded{SM_INVALID_ENUM, std::string(call) + "(" + std::to_string(mode) +
                                         "): use SM_TRIANGLES, SM_TRIANGLE_STRIP or SM_TRIANGLE_FAN"};
    }
}

int param(const float* v, int n, smash::ir::Semantic kind, const char* call) {
    return guard(SM_SHADER_ERROR, [&] {
        if (!v) throw Coded{SM_INVALID_VALUE, std::string(call) + " with a null pointer"};
        Context& c = current(call);
        if (!c.in_begin()) throw Coded{SM_INVALID_OPERATION, std::string(call) + " outside smBegin/smEnd"};
        c.param(v, n, kind, call);
    });
}

int vertex(const float* v, int n, const char* call) {
    return guard(SM_SHADER_ERROR, [&] {
        if (!v) throw Coded{SM_INVALID_VALUE, std::string(call) + " with a null pointer"};
        Context& c = current(call);
        if (!c.in_begin()) throw Coded{SM_INVALID_OPERATION, std::string(call) + " outside smBegin/smEnd"};
        c.vertex(v, n, call);
    });
}

using smash::ir::Semantic;

}  // namespace

std::string& smash::capi::last_error() {
    static thread_local std::string message;
    return message;
}

extern "C" {

int smCreateContext(int width, int height, int threads, unsigned flags, SmContext** context) {
    return guard(SM_INVALID_VALUE, [&] {
        if (!context) throw Coded{SM_INVALID_VALUE, "smCreateContext with a null result pointer"};
        smash::pipeline::ContextOptions o;
        o.width = width, o.height = height, o.threads = threads;
        o.checked = (flags & SM_CONTEXT_CHECKED) != 0;
        const bool four = (flags & SM_CONTEXT_MSAA_4X) != 0, eight = (flags & SM_CONTEXT_MSAA_8X) != 0;
        if (four && eight)
            throw Coded{SM_INVALID_VALUE,
                        "smCreateContext with both SM_CONTEXT_MSAA_4X and SM_CONTEXT_MSAA_8X: pass one"};
        o.samples = four ? 4 : eight ? 8 : 1;
        *context = new SmContext(o);
    });
}

int smDestroyContext(SmContext* context) {
    if (t_current == context) t_current = nullptr;
    delete context;
    return SM_OK;
}

int smMakeCurrent(SmContext* context) {
    t_current = context;
    return SM_OK;
}

SmContext* smGetCurrentContext(void) { return t_current; }
const char* smGetErrorString(void) { return smash::capi::last_error().c_str(); }

int smBegin(unsigned mode) {
    return guard(SM_SHADER_ERROR, [&] {
        Context& c = current("smBegin");
        const auto p = primitive(mode, "smBegin");
        if (c.in_begin()) throw Coded{SM_INVALID_OPERATION, "smBegin inside smBegin/smEnd: call smEnd first"};
        c.begin(p);
    });
}
int smEnd(void) {
    return guard(SM_SHADER_ERROR, [&] {
        Context& c = current("smEnd");
        if (!c.in_begin()) throw Coded{SM_INVALID_OPERATION, "smEnd without smBegin"};
        c.end();
    });
}
int smParam1f(float x) { return param(&x, 1, Semantic::Param, "smParam1f"); }
int smParam2f(float x, float y) {
    const float v[] = {x, y};
    return param(v, 2, Semantic::Param, "smParam2f");
}
int smParam3f(float x, float y, float z) {
    const float v[] = {x, y, z};
    return param(v, 3, Semantic::Param, "smParam3f");
}
int smParam4f(float x, float y, float z, float w) {
    const float v[] = {x, y, z, w};
    return param(v, 4, Semantic::Param, "smParam4f");
}
int smParam1fv(const float* v) { return param(v, 1, Semantic::Param, "smParam1fv"); }
int smParam2fv(const float* v) { return param(v, 2, Semantic::Param, "smParam2fv"); }
int smParam3fv(const float* v) { return param(v, 3, Semantic::Param, "smParam3fv"); }
int smParam4fv(const float* v) { return param(v, 4, Semantic::Param, "smParam4fv"); }
int smVector3fv(const float* v) { return param(v, 3, Semantic::Vector, "smVector3fv"); }
int smNormal3fv(const float* v) { return param(v, 3, Semantic::Normal, "smNormal3fv"); }
int smTexCoord2fv(const float* v) { return param(v, 2, Semantic::TexCoord, "smTexCoord2fv"); }
int smColor3fv(const float* v) { return param(v, 3, Semantic::Color, "smColor3fv"); }
int smColor4fv(const float* v) { return param(v, 4, Semantic::Color, "smColor4fv"); }
int smVertex3f(float x, float y, float z) {
    const float v[] = {x, y, z};
    return vertex(v, 3, "smVertex3f");
}
int smVertex3fv(const float* v) { return vertex(v, 3, "smVertex3fv"); }
int smVertex4f(float x, float y, float z, float w) {
    const float v[] = {x, y, z, w};
    return vertex(v, 4, "smVertex4f");
}
int smVertex4fv(const float* v) { return vertex(v, 4, "smVertex4fv"); }

int smParamArray(unsigned index, int size, size_t stride, size_t count, const float* pointer) {
    return guard(SM_INVALID_VALUE,
                 [&] { current("smParamArray").param_pointer(int(index), size, stride, pointer, count); });
}
int smParamPointer(unsigned index, int size, size_t stride, const float* pointer) {
    return guard(SM_INVALID_VALUE, [&] { current("smParamPointer").param_pointer(int(index), size, stride, pointer); });
}
int smDrawArrays(unsigned mode, int first, int count) {
    return guard(SM_SHADER_ERROR,
                 [&] { current("smDrawArrays").draw_arrays(primitive(mode, "smDrawArrays"), first, count); });
}
int smDrawElements(unsigned mode, int count, const uint32_t* indices) {
    return guard(SM_SHADER_ERROR,
                 [&] { current("smDrawElements").draw_elements(primitive(mode, "smDrawElements"), count, indices); });
}

int smClearColor(float r, float g, float b, float a) {
    return guard(SM_INVALID_VALUE, [&] { current("smClearColor").clear_color(r, g, b, a); });
}
int smClearDepth(float depth) {
    return guard(SM_INVALID_VALUE, [&] { current("smClearDepth").clear_depth(depth); });
}
int smClear(unsigned mask) {
    return guard(SM_INVALID_VALUE, [&] {
        if (mask & ~unsigned(SM_COLOR_BUFFER_BIT | SM_DEPTH_BUFFER_BIT))
            throw Coded{SM_INVALID_VALUE,
                        "smClear: mask has bits other than SM_COLOR_BUFFER_BIT | SM_DEPTH_BUFFER_BIT"};
        current("smClear").clear(mask & SM_COLOR_BUFFER_BIT, mask & SM_DEPTH_BUFFER_BIT);
    });
}
int smViewport(int x, int y, int width, int height) {
    return guard(SM_INVALID_VALUE, [&] { current("smViewport").viewport(x, y, width, height); });
}
int smDepthRange(float near_value, float far_value) {
    return guard(SM_INVALID_VALUE, [&] { current("smDepthRange").depth_range(near_value, far_value); });
}
int smDepthFunc(unsigned func) {
    return guard(SM_INVALID_ENUM, [&] {
        if (func < SM_NEVER || func > SM_ALWAYS)
            throw Coded{SM_INVALID_ENUM, "smDepthFunc(" + std::to_string(func) + "): use SM_NEVER .. SM_ALWAYS"};
        current("smDepthFunc").depth_func(smash::pipeline::DepthFunc(func - SM_NEVER));
    });
}
int smDepthMask(int write) {
    return guard(SM_INVALID_VALUE, [&] { current("smDepthMask").depth_write(write != 0); });
}

namespace {
int enable(unsigned cap, bool on, const char* call) {
    return guard(SM_INVALID_ENUM, [&] {
        Context& c = current(call);
        if (cap == SM_DEPTH_TEST) c.depth_test(on);
        else if (cap == SM_CULL_FACE) c.cull(on ? smash::pipeline::CullMode::Back : smash::pipeline::CullMode::None);
        else if (cap == SM_BLEND) c.blend(on);
        else if (cap == SM_SCISSOR_TEST) c.scissor_test(on);
        else if (cap == SM_ALPHA_TEST) c.alpha_test(on);
        else
            throw Coded{SM_INVALID_ENUM, std::string(call) + "(" + std::to_string(cap) +
                                             "): use SM_DEPTH_TEST, SM_CULL_FACE, SM_BLEND, SM_SCISSOR_TEST or "
                                             "SM_ALPHA_TEST"};
    });
}
// smCullFace chooses the face culling removes once smEnable(SM_CULL_FACE) is on.
thread_local unsigned t_cull_face = SM_BACK;
}  // namespace

int smEnable(unsigned capability) {
    if (capability == SM_CULL_FACE && t_current) {
        return guard(SM_INVALID_ENUM, [&] {
            using smash::pipeline::CullMode;
            current("smEnable")
                .cull(t_cull_face == SM_FRONT  ? CullMode::Front
                      : t_cull_face == SM_BACK ? CullMode::Back
                                               : CullMode::FrontAndBack);
        });
    }
    return enable(capability, true, "smEnable");
}
int smDisable(unsigned capability) { return enable(capability, false, "smDisable"); }
int smAlphaFunc(unsigned func, float ref) {
    return guard(SM_INVALID_ENUM, [&] {
        if (func != SM_GEQUAL)
            throw Coded{SM_INVALID_ENUM, "smAlphaFunc(" + std::to_string(func) +
                                             "): smash's alpha test keeps alpha >= ref: use SM_GEQUAL"};
        if (ref != ref) throw Coded{SM_INVALID_VALUE, "smAlphaFunc(SM_GEQUAL, NaN): the reference must be a number"};
        current("smAlphaFunc").alpha_ref(ref);
    });
}
int smCullFace(unsigned face) {
    return guard(SM_INVALID_ENUM, [&] {
        if (face != SM_FRONT && face != SM_BACK && face != SM_FRONT_AND_BACK)
            throw Coded{SM_INVALID_ENUM, "smCullFace: use SM_FRONT, SM_BACK or SM_FRONT_AND_BACK"};
        current("smCullFace");
        t_cull_face = face;
    });
}
int smFrontFace(unsigned winding) {
    return guard(SM_INVALID_ENUM, [&] {
        if (winding != SM_CW && winding != SM_CCW) throw Coded{SM_INVALID_ENUM, "smFrontFace: use SM_CW or SM_CCW"};
        current("smFrontFace").front_face_ccw(winding == SM_CCW);
    });
}
int smFinish(void) {
    return guard(SM_INVALID_OPERATION, [&] { current("smFinish").finish(); });
}
namespace {
using smash::pipeline::BlendEquation;
using smash::pipeline::BlendFactor;
BlendEquation equation(unsigned mode, const char* call) {
    switch (mode) {
    case SM_FUNC_ADD: return BlendEquation::Add;
    case SM_FUNC_SUBTRACT: return BlendEquation::Subtract;
    case SM_FUNC_REVERSE_SUBTRACT: return BlendEquation::ReverseSubtract;
    case SM_MIN: return BlendEquation::Min;
    case SM_MAX: return BlendEquation::Max;
    default:
        throw Coded{SM_INVALID_ENUM,
                    std::string(call) + "(" + std::to_string(mode) +
                        "): use SM_FUNC_ADD, SM_FUNC_SUBTRACT, SM_FUNC_REVERSE_SUBTRACT, SM_MIN or SM_MAX"};
    }
}
BlendFactor factor(unsigned f, const char* call) {
    switch (f) {
    case SM_ZERO: return BlendFactor::Zero;
    case SM_ONE: return BlendFactor::One;
    case SM_SRC_COLOR: return BlendFactor::SrcColor;
    case SM_ONE_MINUS_SRC_COLOR: return BlendFactor::OneMinusSrcColor;
    case SM_DST_COLOR: return BlendFactor::DstColor;
    case SM_ONE_MINUS_DST_COLOR: return BlendFactor::OneMinusDstColor;
    case SM_SRC_ALPHA: return BlendFactor::SrcAlpha;
    case SM_ONE_MINUS_SRC_ALPHA: return BlendFactor::OneMinusSrcAlpha;
    case SM_DST_ALPHA: return BlendFactor::DstAlpha;
    case SM_ONE_MINUS_DST_ALPHA: return BlendFactor::OneMinusDstAlpha;
    case SM_CONSTANT_COLOR: return BlendFactor::ConstantColor;
    case SM_ONE_MINUS_CONSTANT_COLOR: return BlendFactor::OneMinusConstantColor;
    case SM_CONSTANT_ALPHA: return BlendFactor::ConstantAlpha;
    case SM_ONE_MINUS_CONSTANT_ALPHA: return BlendFactor::OneMinusConstantAlpha;
    case SM_SRC_ALPHA_SATURATE: return BlendFactor::SrcAlphaSaturate;
    default:
        throw Coded{SM_INVALID_ENUM, std::string(call) + ": " + std::to_string(f) +
                                         " is not a blend factor: use SM_ZERO, SM_ONE, SM_SRC_COLOR .. "
                                         "SM_SRC_ALPHA_SATURATE or SM_CONSTANT_COLOR .. SM_ONE_MINUS_CONSTANT_ALPHA"};
    }
}
}  // namespace
int smBlendEquation(unsigned mode) { return smBlendEquationSeparate(mode, mode); }
int smBlendEquationSeparate(unsigned mode_rgb, unsigned mode_alpha) {
    return guard(SM_INVALID_ENUM, [&] {
        const char* call = "smBlendEquation";
        Context& c = current(call);
        c.blend_equation(equation(mode_rgb, call), equation(mode_alpha, call));
    });
}
int smBlendFunc(unsigned src, unsigned dst) { return smBlendFuncSeparate(src, dst, src, dst); }
int smBlendFuncSeparate(unsigned src_rgb, unsigned dst_rgb, unsigned src_alpha, unsigned dst_alpha) {
    return guard(SM_INVALID_ENUM, [&] {
        const char* call = "smBlendFunc";
        Context& c = current(call);
        c.blend_func(factor(src_rgb, call), factor(dst_rgb, call), factor(src_alpha, call), factor(dst_alpha, call));
    });
}
int smBlendColor(float r, float g, float b, float a) {
    return guard(SM_INVALID_VALUE, [&] { current("smBlendColor").blend_color(r, g, b, a); });
}
int smColorMask(int r, int g, int b, int a) {
    return guard(SM_INVALID_VALUE, [&] { current("smColorMask").color_mask(r != 0, g != 0, b != 0, a != 0); });
}
int smScissor(int x, int y, int width, int height) {
    return guard(SM_INVALID_VALUE, [&] { current("smScissor").scissor(x, y, width, height); });
}
int smReadColor(float* rgba) {
    return guard(SM_INVALID_VALUE, [&] {
        if (!rgba) throw Coded{SM_INVALID_VALUE, "smReadColor with a null pointer"};
        current("smReadColor").read_color(rgba);
    });
}
int smReadDepth(float* depth) {
    return guard(SM_INVALID_VALUE, [&] {
        if (!depth) throw Coded{SM_INVALID_VALUE, "smReadDepth with a null pointer"};
        current("smReadDepth").read_depth(depth);
    });
}
int smWriteEXR(const char* path, unsigned flags, const char* description) {
    return guard(SM_IO_ERROR, [&] {
        smash::pipeline::ExrOptions o;
        o.half = !(flags & SM_EXR_FLOAT);
        o.depth = (flags & SM_EXR_DEPTH) != 0;
        o.description = description ? description : "";
        current("smWriteEXR").write_exr(path ? path : "", o);
    });
}
int smWriteEXRCamera(const char* path, unsigned flags, const char* description, const float world_to_camera[16],
                     const float projection[16]) {
    return guard(SM_IO_ERROR, [&] {
        if (!world_to_camera || !projection) throw Coded{SM_INVALID_VALUE, "smWriteEXRCamera with a null matrix"};
        smash::pipeline::ExrOptions o;
        o.half = !(flags & SM_EXR_FLOAT);
        o.depth = (flags & SM_EXR_DEPTH) != 0;
        o.description = description ? description : "";
        smash::pipeline::ExrCamera c;
        std::copy(world_to_camera, world_to_camera + 16, c.world_to_camera.begin());
        std::copy(projection, projection + 16, c.projection.begin());
        smash::pipeline::Context& ctx = current("smWriteEXRCamera");
        c.depth_near = ctx.depth_range()[0];
        c.depth_far = ctx.depth_range()[1];
        o.camera = c;
        ctx.write_exr(path ? path : "", o);
    });
}
int smGetStats(SmStats* stats) {
    return guard(SM_INVALID_VALUE, [&] {
        if (!stats) throw Coded{SM_INVALID_VALUE, "smGetStats with a null pointer"};
        *stats = current("smGetStats").stats();
    });
}
int smResetStats(void) {
    return guard(SM_INVALID_OPERATION, [&] { current("smResetStats").reset_stats(); });
}

}  // extern "C"
