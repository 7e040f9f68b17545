// Shader files (SmShader::save / load): every example scene drawn with shaders loaded from files
// gives the frame its C++ shaders give, bit for bit; and the binding mistakes a loading program
// can make are refused with a message naming the file and the name.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "harness.hpp"
#include "smash/ir/printer.hpp"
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

}  // namespace
}  // namespace smash::scene_test
