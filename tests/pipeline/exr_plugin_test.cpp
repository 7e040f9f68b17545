// The OpenEXR plugin (libsmash_exr.so): not mapped by a program that never reads or writes an EXR,
// loaded from beside libsmash_ir on the first EXR call, and a missing file, a file that is not
// the plugin or a plugin of another smash build refused with an Error naming the path, the cause
// and the fix, after which the real plugin still loads. Each case runs smash_exr_plugin_child, a
// fresh process (a plugin once loaded stays loaded).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "pipeline/scratch_dir.hpp"

namespace {

struct ExrPlugin : smash::test::ScratchDir {
    ExrPlugin() : ScratchDir("smash-exr-plugin-test-") {}
    // The child's output, with its exit status as a last line "exit N".
    std::string child(const std::string& plugin = "") const {
        std::string cmd = "'" SMASH_EXR_PLUGIN_CHILD "' '" + dir.string() + "'";
        if (!plugin.empty()) cmd += " '" + plugin + "'";
        std::string out;
        FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
        if (!pipe) return "popen failed";
        char buf[512];
        for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
        const int status = ::pclose(pipe);
        return out + "exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
    }
    // The text of the child's "refused" line.
    static std::string refusal(const std::string& out) {
        const size_t at = out.find("refused ");
        if (at == std::string::npos) return "";
        return out.substr(at + 8, out.find('\n', at) - at - 8);
    }
    // What every run ends with: the real plugin loaded after all, and the round trip exact.
    static void expect_loaded_after_all(const std::string& out) {
        EXPECT_NE(out.find("exr 1\nround trip exact\nexit 0"), std::string::npos) << out;
    }
};

}  // namespace

TEST_F(ExrPlugin, NotMappedUntilTheFirstExrThenLoaded) {
    const std::string out = child();
    // OpenEXR is in no DT_NEEDED of the program (else it would be mapped at start), and the
    // pipeline without EXR does not load the plugin.
    EXPECT_NE(out.find("start 0\npipeline 0\n"), std::string::npos) << out;
    expect_loaded_after_all(out);
}

TEST_F(ExrPlugin, MissingFileNamesThePathAndTheFix) {
    const std::string missing = (dir / "no-such-plugin.so").string();
    const std::string out = child(missing);
    const std::string why = refusal(out);
    EXPECT_NE(why.find("cannot write EXR '" + (dir / "refused.exr").string() + "'"), std::string::npos) << out;
    EXPECT_NE(why.find("smash's OpenEXR plugin '" + missing + "'"), std::string::npos) << out;
    EXPECT_NE(why.find("No such file"), std::string::npos) << out;
    EXPECT_NE(why.find("reinstall smash"), std::string::npos) << out;
    expect_loaded_after_all(out);
}

TEST_F(ExrPlugin, FileThatIsNoLibraryIsRefused) {
    const std::string text = file("libsmash_exr.so", "not a shared object\n");
    const std::string out = child(text);
    const std::string why = refusal(out);
    EXPECT_NE(why.find("'" + text + "'"), std::string::npos) << out;
    EXPECT_NE(why.find("reinstall smash"), std::string::npos) << out;
    expect_loaded_after_all(out);
}

TEST_F(ExrPlugin, LibraryWithoutTheEntryIsRefused) {
    const std::string out = child(SMASH_IR_LIBRARY);
    const std::string why = refusal(out);
    EXPECT_NE(why.find("'" SMASH_IR_LIBRARY "'"), std::string::npos) << out;
    EXPECT_NE(why.find("is not that plugin (it has no smash_exr_plugin_v1)"), std::string::npos) << out;
    expect_loaded_after_all(out);
}

TEST_F(ExrPlugin, PluginOfAnotherBuildIsRefusedUncalled) {
    const std::string out = child(SMASH_EXR_OTHER_BUILD);
    const std::string why = refusal(out);
    EXPECT_NE(why.find("'" SMASH_EXR_OTHER_BUILD "'"), std::string::npos) << out;
    EXPECT_NE(why.find("it belongs to another smash build (another smash build for the tests)"), std::string::npos)
        << out;
    EXPECT_NE(why.find("reinstall smash"), std::string::npos) << out;
    EXPECT_EQ(out.find("refused nothing"), std::string::npos) << out;
    expect_loaded_after_all(out);
}
