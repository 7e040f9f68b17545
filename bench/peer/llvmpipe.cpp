#include "llvmpipe.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <vector>

namespace smash::peer {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

GLuint compile(GLenum kind, const std::string& source, const char* name) {
    const GLuint s = glCreateShader(kind);
    const char* src = source.c_str();
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("llvmpipe: the ") + name + " shader does not compile:\n" + log);
    }
    return s;
}

void set_sampling(GLenum target, GLint min_filter, int max_level) {
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, min_filter);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(target, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, max_level);
}

}  // namespace

struct LlvmpipeRenderer::Impl {
    const PeerScene& scene;
    OSMesaContext context = nullptr;
    // OSMesa needs a window-system buffer to make the context current; the frame goes to the FBO.
    std::vector<uint8_t> window{std::vector<uint8_t>(16 * 16 * 4)};
    GLuint vao = 0, vbo = 0, ebo = 0, fbo = 0, colour_rb = 0, depth_rb = 0, query = 0;
    int samples = 1;
    GLuint resolve_fbo = 0, resolve_rb = 0;  // samples > 1: the single-sample frame the blit resolves into
    GLuint kd_tex = 0, ks_tex = 0, kd_tab = 0, ks_tab = 0;
    struct Program {
        GLuint id = 0;
        double compile_ms = 0, first_frame_ms = 0;
        Clock::time_point first_pixel;
    };
    std::optional<Program> programs[2];

    Impl(const PeerScene& s, int n) : scene(s), samples(n) {
        // clang-format off
        const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                               OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
        // clang-format on
        context = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!context) throw std::runtime_error("llvmpipe: OSMesaCreateContextAttribs gave no GL 3.3 core context");
        if (!OSMesaMakeCurrent(context, window.data(), GL_UNSIGNED_BYTE, 16, 16))
            throw std::runtime_error("llvmpipe: OSMesaMakeCurrent failed");

        glGenVertexArrays(1, &vao);
        glBindVertexArray(vao);
        glGenBuffers(1, &vbo);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(s.vertices.size() * sizeof(float)), s.vertices.data(), GL_STATIC_DRAW);
        const GLsizei stride = PeerScene::floats_per_vertex * sizeof(float);
        const int sizes[3] = {3, 3, 2}, offsets[3] = {0, 3, 6};
        for (GLuint a = 0; a < 3; ++a) {
            glEnableVertexAttribArray(a);
            glVertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, stride,
                                  reinterpret_cast<const void*>(size_t(offsets[a]) * sizeof(float)));
        }
        glGenBuffers(1, &ebo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(s.indices.size() * sizeof(uint32_t)), s.indices.data(),
                     GL_STATIC_DRAW);

        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        auto make_2d = [](const MipChain& chain) {
            GLuint t = 0;
            glGenTextures(1, &t);
            glBindTexture(GL_TEXTURE_2D, t);
            for (size_t k = 0; k < chain.size(); ++k)
                glTexImage2D(GL_TEXTURE_2D, GLint(k), GL_RGBA8, chain[k].width, chain[k].height, 0, GL_RGBA,
                             GL_UNSIGNED_BYTE, chain[k].rgba8.data());
            set_sampling(GL_TEXTURE_2D, GL_LINEAR_MIPMAP_LINEAR, int(chain.size()) - 1);
            return t;
        };
        auto make_1d = [](const TextureLevel& level) {
            GLuint t = 0;
            glGenTextures(1, &t);
            glBindTexture(GL_TEXTURE_1D, t);
            glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, level.width, 0, GL_RGBA, GL_UNSIGNED_BYTE, level.rgba8.data());
            set_sampling(GL_TEXTURE_1D, GL_LINEAR, 0);
            return t;
        };
        kd_tex = make_2d(s.kd_tex);
        ks_tex = make_2d(s.ks_tex);
        kd_tab = make_1d(s.kd_tab);
        ks_tab = make_1d(s.ks_tab);

        const auto storage = [&](GLenum format) {
            if (samples > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, s.width, s.height);
            else glRenderbufferStorage(GL_RENDERBUFFER, format, s.width, s.height);
        };
        glGenRenderbuffers(1, &colour_rb);
        glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
        storage(GL_RGBA32F);
        glGenRenderbuffers(1, &depth_rb);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
        storage(GL_DEPTH_COMPONENT32F);
        if (samples > 1) {
            glGenRenderbuffers(1, &resolve_rb);
            glBindRenderbuffer(GL_RENDERBUFFER, resolve_rb);
            glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, s.width, s.height);
            glGenFramebuffers(1, &resolve_fbo);
            glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb);
            if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
                throw std::runtime_error("llvmpipe: the RGBA32F resolve framebuffer is incomplete");
        }
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw std::runtime_error("llvmpipe: the RGBA32F / DEPTH_COMPONENT32F framebuffer (" +
                                     std::to_string(samples) + " samples) is incomplete");
        if (samples > 1) {
            GLint got = 0;
            glGetIntegerv(GL_SAMPLES, &got);
            if (got != samples)
                throw std::runtime_error("llvmpipe: asked for " + std::to_string(samples) + " samples, got " +
                                         std::to_string(got));
        }
        glViewport(0, 0, s.width, s.height);
        glDepthRange(0.0, 1.0);
        glDisable(GL_CULL_FACE);
        glDisable(GL_BLEND);
        glDisable(GL_STENCIL_TEST);
        glDisable(GL_SCISSOR_TEST);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glClearColor(0, 0, 0, 0);
        glClearDepth(1.0);
        glGenQueries(1, &query);
        // Touch the framebuffer once so that its first use is not billed to the first frame.
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glFinish();
        if (glGetError() != GL_NO_ERROR) throw std::runtime_error("llvmpipe: GL error while setting up the scene");
    }

    ~Impl() {
        if (!context) return;
        for (auto& p : programs)
            if (p) glDeleteProgram(p->id);
        const GLuint textures[] = {kd_tex, ks_tex, kd_tab, ks_tab};
        glDeleteTextures(4, textures);
        glDeleteQueries(1, &query);
        glDeleteFramebuffers(1, &fbo);
        if (resolve_fbo) glDeleteFramebuffers(1, &resolve_fbo);
        if (resolve_rb) glDeleteRenderbuffers(1, &resolve_rb);
        glDeleteRenderbuffers(1, &colour_rb);
        glDeleteRenderbuffers(1, &depth_rb);
        glDeleteBuffers(1, &vbo);
        glDeleteBuffers(1, &ebo);
        glDeleteVertexArrays(1, &vao);
        OSMesaDestroyContext(context);
    }

    void frame() {
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDrawElements(GL_TRIANGLES, GLsizei(scene.indices.size()), GL_UNSIGNED_INT, nullptr);
        if (samples > 1) {  // the resolve (a box filter in llvmpipe) is part of the frame
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
            glBlitFramebuffer(0, 0, scene.width, scene.height, 0, 0, scene.width, scene.height, GL_COLOR_BUFFER_BIT,
                              GL_NEAREST);
            glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        }
        glFinish();
    }

    Program build(Shading which) {
        Program p;
        const auto t0 = Clock::now();
        const GLuint vs = compile(GL_VERTEX_SHADER, glsl_vertex_shader(), "vertex");
        const GLuint fs = compile(GL_FRAGMENT_SHADER, glsl_fragment_shader(which), shading_name(which));
        p.id = glCreateProgram();
        glAttachShader(p.id, vs);
        glAttachShader(p.id, fs);
        glLinkProgram(p.id);
        GLint ok = 0;
        glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
        if (!ok) {
            char log[4096] = {};
            glGetProgramInfoLog(p.id, sizeof log, nullptr, log);
            throw std::runtime_error(std::string("llvmpipe: the ") + shading_name(which) + " program does not link:\n" +
                                     log);
        }
        glDeleteShader(vs);
        glDeleteShader(fs);
        p.compile_ms = ms_since(t0);

        glUseProgram(p.id);
        auto loc = [&](const char* name) { return glGetUniformLocation(p.id, name); };
        glUniformMatrix4fv(loc("modelview"), 1, GL_FALSE, &scene.modelview[0][0]);
        glUniformMatrix4fv(loc("perspective"), 1, GL_FALSE, &scene.perspective[0][0]);
        glUniformMatrix3fv(loc("normal_matrix"), 1, GL_FALSE, &scene.normal_matrix[0][0]);
        glUniform3fv(loc("light_position"), 1, &scene.light_position[0]);
        glUniform3fv(loc("light_color"), 1, &scene.light_color[0]);
        if (which == Shading::phong) {
            glUniform1i(loc("kd_tex"), 0);
            glUniform1i(loc("ks_tex"), 1);
        } else {
            const glm::mat3 a(scene.marble_a);
            glUniformMatrix3fv(loc("A"), 1, GL_FALSE, &a[0][0]);
            glUniform1i(loc("kd_tab"), 0);
            glUniform1i(loc("ks_tab"), 1);
        }
        bind_textures(which);
        const auto t1 = Clock::now();
        frame();
        p.first_pixel = Clock::now();
        p.first_frame_ms = ms_since(t1);
        return p;
    }

    void bind_textures(Shading which) {
        const GLenum target = which == Shading::phong ? GL_TEXTURE_2D : GL_TEXTURE_1D;
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(target, which == Shading::phong ? kd_tex : kd_tab);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(target, which == Shading::phong ? ks_tex : ks_tab);
    }
};

LlvmpipeRenderer::LlvmpipeRenderer(const PeerScene& scene, int samples)
    : impl_(std::make_unique<Impl>(scene, samples)) {}
LlvmpipeRenderer::~LlvmpipeRenderer() = default;

std::string LlvmpipeRenderer::renderer() const {
    auto str = [](GLenum e) {
        const GLubyte* s = glGetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return str(GL_RENDERER) + ", " + str(GL_VERSION);
}

int LlvmpipeRenderer::rasteriser_threads() const {
    int n = 0;
    for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
        std::ifstream comm(task.path() / "comm");
        std::string name;
        if (comm >> name && name.rfind("llvmpipe", 0) == 0) ++n;
    }
    return n;
}

LlvmpipeTiming LlvmpipeRenderer::render(Shading which, Image& out, int frames, int warmup) {
    Impl& g = *impl_;
    auto& program = g.programs[int(which)];
    if (!program) program = g.build(which);
    glUseProgram(program->id);
    g.bind_textures(which);

    LlvmpipeTiming t;
    t.compile_ms = program->compile_ms;
    t.first_frame_ms = program->first_frame_ms;
    t.first_pixel = program->first_pixel;
    for (int i = 0; i < warmup; ++i) {
        if (i == 0) glBeginQuery(GL_SAMPLES_PASSED, g.query);
        g.frame();
        if (i == 0) {
            glEndQuery(GL_SAMPLES_PASSED);
            // GL 3.3's 64-bit query is not among libOSMesa's exported symbols; fetch it.
            static const auto get_query_i64 =
                reinterpret_cast<PFNGLGETQUERYOBJECTI64VPROC>(OSMesaGetProcAddress("glGetQueryObjecti64v"));
            GLint64 n = 0;
            if (get_query_i64) {
                get_query_i64(g.query, GL_QUERY_RESULT, &n);
            } else {
                GLuint n32 = 0;
                glGetQueryObjectuiv(g.query, GL_QUERY_RESULT, &n32);
                n = n32;
            }
            t.samples_passed = n;
        }
    }
    std::vector<double> ms(size_t(std::max(frames, 1)));
    for (double& m : ms) {
        const auto t0 = Clock::now();
        g.frame();
        m = ms_since(t0);
    }
    t.frames = int(ms.size());
    t.min_ms = *std::min_element(ms.begin(), ms.end());
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    t.median_ms = ms[ms.size() / 2];
    if (ms.size() % 2 == 0)
        t.median_ms = 0.5 * (t.median_ms + *std::max_element(ms.begin(), ms.begin() + ms.size() / 2));

    out.resize(g.scene.width, g.scene.height);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    if (g.samples > 1) glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolve_fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, g.scene.width, g.scene.height, GL_RGBA, GL_FLOAT, out.rgba.data());
    if (g.samples > 1) glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
    if (glGetError() != GL_NO_ERROR) throw std::runtime_error("llvmpipe: GL error while rendering");
    return t;
}

}  // namespace smash::peer
