// The command line the startup children share: the scene, its size and the thread count.
// A bad one exits 2, like the parent.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "peer_scene.hpp"

namespace smash::startup {

struct ChildArgs {
    peer::Shading scene = peer::Shading::phong;
    int width = 1920, height = 1080, threads = 1;
    bool compile = false;          // smash child: time jit::compile per shader instead of drawing
    bool wait_background = false;  // smash child: let Auto's Full kernels reach the disk cache
    std::string save_shaders;      // smash child: write the scene's shader files here, draw nothing
    std::string shader_files;      // smash child: draw with the shader files here, not captured ones
};

[[noreturn]] inline void child_usage(const char* self, const std::string& why) {
    std::fprintf(stderr,
                 "%s: %s\nusage: %s phong|marble [--width W] [--height H] [--threads T] [--wait-background]\n"
                 "       %s --compile\n",
                 self, why.c_str(), self, self);
    std::exit(2);
}

inline int positive_int(const char* self, const std::string& flag, const char* text) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (!*text || *end || v < 1 || v > 1 << 16)
        child_usage(self, flag + " needs a positive integer, not '" + text + "'");
    return int(v);
}

inline ChildArgs parse_child_args(int argc, char** argv) {
    ChildArgs a;
    const char* self = argv[0];
    bool scene_given = false;
    for (int i = 1; i < argc; ++i) {
        const std::string s = argv[i];
        auto value = [&] {
            if (i + 1 >= argc) child_usage(self, s + " needs a value");
            return argv[++i];
        };
        if (s == "phong" || s == "marble") {
            a.scene = s == "phong" ? peer::Shading::phong : peer::Shading::marble;
            scene_given = true;
        } else if (s == "--width") a.width = positive_int(self, s, value());
        else if (s == "--height") a.height = positive_int(self, s, value());
        else if (s == "--threads") a.threads = positive_int(self, s, value());
        else if (s == "--compile") a.compile = true;
        else if (s == "--wait-background") a.wait_background = true;
        else if (s == "--save-shaders") a.save_shaders = value();
        else if (s == "--shader-files") a.shader_files = value();
        else child_usage(self, "unknown argument '" + s + "'");
    }
    if (!scene_given && !a.compile) child_usage(self, "name a scene");
    return a;
}

// Where a scene's shader files are: DIR/phong.vs.smsh and DIR/phong.fs.smsh.
inline std::string shader_file(const std::string& dir, peer::Shading s, const char* stage) {
    return dir + "/" + peer::shading_name(s) + "." + stage + ".smsh";
}

}  // namespace smash::startup
