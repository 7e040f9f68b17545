// Shader files (SmShader::save / load): every example scene drawn with shaders loaded from files
// gives the frame its C++ shaders give, bit for bit; and the binding mistakes a loading program
// can make are refused with a message naming the file and the name.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "harness.hpp"
#include "smash/atomic_file.hpp"
#include "smash/ir/printer.hpp"
#include "smash/sha256.hpp"
#include "smash/smash.hpp"

namespace smash::scene_test {
namespace {

namespace fs = std::filesystem;

struct TempDir {
    std::string path;
    TempDir() {
        char pattern[] = "/tmp/smash-shader-files-XXXXXX";
        path = mkdtemp(pattern);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

std::vector<float> draw(examples::Scene& scene, const examples::View& view) {
    pipeline::ContextOptions o;
    o.width = width, o.height = height, o.threads = 2;
    pipeline::Context ctx(o);
    scene.bind(ctx);
    scene.prepare(view);
    scene.frame(ctx);
    std::vector<float> rgba(size_t(4) * ctx.width() * ctx.height());
    ctx.read_color(rgba.data());
    return rgba;
}

TEST(ShaderFiles, EveryExampleSceneDrawsTheSameFromFiles) {
    TempDir dir;
    for (const examples::SceneInfo& info : examples::scene_list())
        for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
            SCOPED_TRACE(std::string(info.name) + " " + ir::to_string(tier));
            std::unique_ptr<examples::Scene> scene = examples::make_scene(info.name, tier);
            const NamedView v = views(*scene)[1];
            const std::vector<float> original = draw(*scene, v.view);
            // The showcase holds four objects with attributes of one name ("modelview"), so its
            // loads say which object each name means.
            const bool shared_names = std::string(info.name) == "showcase";
            int k = 0;
            for (SmShader* s : scene->shaders()) {
                const std::string path = dir.path + "/" + info.name + std::to_string(k++) + ".smsh";
                s->save(path);
                const SmShader loaded = shared_names ? SmShader::load(path, SmBindings::of(*s)) : SmShader::load(path);
                // The file holds what compile() compiles: constant attributes folded in.
                EXPECT_EQ(loaded.dump(), ir::print(s->compile().jit_kernel().program)) << path;
                EXPECT_EQ(loaded.depth(), s->depth());
                EXPECT_EQ(loaded.tier(), s->tier());
                *s = loaded;
            }
            const std::vector<float> from_files = draw(*scene, v.view);
            ASSERT_EQ(from_files.size(), original.size());
            size_t differing = 0;
            for (size_t i = 0; i < original.size(); ++i)
                differing += std::memcmp(&from_files[i], &original[i], sizeof(float)) != 0;
            EXPECT_EQ(differing, 0u);
        }
}

void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
    try {
        f();
        ADD_FAILURE() << "no smash::Error";
    } catch (const Error& e) {
        for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
}

TEST(ShaderFiles, BindingMistakesAreRefused) {
    TempDir dir;
    const std::string path = dir.path + "/tinted.smsh";
    {
        SmAttributeColor3f tint("tint");
        SmTexture2D<3> pattern("pattern");
        SmShader s = SmBeginShader(0, "tinted");
        {
            SmInputTexCoord2f uv;
            SmOutputColor3f c;
            c = tint * pattern[uv];
        }
        SmEndShader();
        s.save(path);
        // Two of one name: ambiguous unless SmBindings says which.
        SmAttributeColor3f tint2("tint");
        expect_error([&] { SmShader::load(path); }, {path, "'tint'", "2 of that name", "SmBindings"});
        const SmShader ok = SmShader::load(path, SmBindings().attribute("tint", tint2));
        EXPECT_EQ(ok.program().uniforms.at(0).attribute, tint2.id());
        EXPECT_EQ(ok.program().textures.at(0).texture, pattern.id());
    }
    // Nothing of those names now.
    expect_error([&] { SmShader::load(path); }, {path, "attribute 'tint'", "does not have"});
    {
        SmAttributeParam1f tint("tint");  // one word where the file wants three
        SmTexture2D<3> pattern("pattern");
        expect_error([&] { SmShader::load(path); }, {path, "'tint'", "3 word(s)", "has 1"});
    }
    {
        SmAttributeColor3f tint("tint");
        SmTexture2D<3> pattern("pattern", SmSampler::with(Wrap::Clamp, Filter::Nearest));
        expect_error([&] { SmShader::load(path); }, {path, "texture 'pattern'", "same sampler"});
    }
    {
        SmAttributeColor3f anonymous;
        SmShader s = SmBeginShader(0, "anon");
        {
            SmInputColor3f x;
            SmOutputColor3f c;
            c = anonymous * x;
        }
        SmEndShader();
        expect_error([&] { s.save(dir.path + "/anon.smsh"); }, {"anon", "has no name"});
        EXPECT_FALSE(fs::exists(dir.path + "/anon.smsh"));
    }
    expect_error([&] { SmShader::load(dir.path + "/missing.smsh"); }, {"missing.smsh"});
}

// The disk cache off for one test, so that kernels come only from LLVM or from shader files.
struct NoDiskCache {
    jit::CacheOptions saved = jit::cache_options();
    NoDiskCache() {
        jit::CacheOptions off = saved;
        off.enabled = false;
        jit::set_cache_options(off);
    }
    ~NoDiskCache() { jit::set_cache_options(saved); }
};

size_t differing_floats(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) return std::max(a.size(), b.size());
    size_t n = 0;
    for (size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
    return n;
}

std::string read_bytes(const std::string& path) { return read_file(path, "test", 64u << 20); }

// A shader file whose kernel blobs are each changed by `edit`, its checksum line written again, so
// that the file reads and only the JIT's own checks can refuse the kernels. Returns how many.
size_t edit_kernels(const std::string& path, const std::function<void(std::string&)>& edit) {
    const std::string text = read_bytes(path);
    std::string body = text.substr(0, text.rfind("sha256 "));
    size_t edited = 0;
    for (size_t at = body.find("\nkernel "); at != std::string::npos; at = body.find("\nkernel ", at + 1)) {
        const size_t start = body.find('\n', at + 1) + 1;
        const size_t size = std::stoul(body.substr(at + 8, start - at - 9));
        std::string blob = body.substr(start, size);
        edit(blob);
        EXPECT_EQ(blob.size(), size) << "edits keep the size";
        body.replace(start, size, blob);
        at = start + size - 1;  // the search goes on from the newline that ends the blob
        ++edited;
    }
    write_file_atomically(path, body + "sha256 " + sha256_hex(body) + "\n", "test");
    return edited;
}

// Shader files carry the native kernels the saving process made of them: a process that loads
// them draws without LLVM (no kernel compiled), the same frame bit for bit; a kernel damaged or
// made for another machine is refused by the JIT's own checks and compiled instead.
TEST(ShaderFiles, CarryTheirKernels) {
    TempDir dir;
    NoDiskCache off;
    for (const examples::SceneInfo& info : examples::scene_list()) {
        SCOPED_TRACE(info.name);
        std::unique_ptr<examples::Scene> scene = examples::make_scene(info.name, ir::Tier::Accurate);
        const NamedView v = views(*scene)[1];
        jit::forget_process_kernels();
        const std::vector<float> original = draw(*scene, v.view);
        jit::wait_for_background_compiles();  // the Full kernels are the ones files carry
        const bool shared_names = std::string(info.name) == "showcase";
        std::vector<std::string> paths;
        std::vector<SmBindings> bindings;
        for (SmShader* s : scene->shaders()) {
            paths.push_back(dir.path + "/" + info.name + std::to_string(paths.size()) + ".smsh");
            bindings.push_back(shared_names ? SmBindings::of(*s) : SmBindings());
            s->save(paths.back());
        }
        auto draw_from_files = [&] {
            jit::forget_process_kernels();
            for (size_t k = 0; k < paths.size(); ++k) *scene->shaders()[k] = SmShader::load(paths[k], bindings[k]);
            return draw(*scene, v.view);
        };
        const jit::CacheStats before = jit::cache_stats();
        EXPECT_EQ(differing_floats(draw_from_files(), original), 0u);
        const jit::CacheStats loaded = jit::cache_stats();
        EXPECT_EQ(loaded.misses, before.misses) << "a kernel was compiled although the files carry them";
        EXPECT_GE(loaded.file_hits, before.file_hits + 2);
        EXPECT_EQ(loaded.file_refused, before.file_refused);

        // Every kernel of every file changed by `edit`: each refused by the JIT's own checks and
        // compiled instead, the same frame.
        auto expect_all_refused = [&](const std::function<void(std::string&)>& edit) {
            const jit::CacheStats start = jit::cache_stats();
            size_t kernels = 0;
            for (const std::string& p : paths) kernels += edit_kernels(p, edit);
            EXPECT_GE(kernels, 2u);
            EXPECT_EQ(differing_floats(draw_from_files(), original), 0u);
            const jit::CacheStats end = jit::cache_stats();
            EXPECT_EQ(end.file_refused, start.file_refused + kernels);
            EXPECT_EQ(end.file_hits, start.file_hits);
            EXPECT_GE(end.misses, start.misses + 2);
        };
        // One object byte flipped: the object checksum refuses it.
        expect_all_refused([](std::string& blob) { blob[blob.size() - 100] ^= 0x20; });
        // Saved again, then made another CPU's (its host signature changed).
        jit::wait_for_background_compiles();
        for (size_t k = 0; k < paths.size(); ++k) scene->shaders()[k]->save(paths[k]);
        expect_all_refused([](std::string& blob) {
            const size_t host = blob.find("\nhost ") + 7;
            blob[host] = blob[host] == '0' ? '1' : '0';
        });
    }
}

}  // namespace
}  // namespace smash::scene_test
