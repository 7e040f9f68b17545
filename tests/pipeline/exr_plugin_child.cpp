// smash_exr_plugin_child DIR [PLUGIN]: a process of its own for the OpenEXR plugin's tests
// (exr_plugin_test.cpp), since a plugin once loaded stays loaded. It prints one line per step:
//   start M         M = 1 when OpenEXR or the plugin is mapped before main does anything
//   pipeline M      the same after a PNG preview of a framebuffer (the pipeline without EXR)
//   refused ERROR   with PLUGIN: write_exr with the plugin looked for at PLUGIN, the Error's text
//   exr M           the same after write_exr into DIR and read_exr back (the plugin beside libsmash_ir)
//   round trip R    "exact" when the pixels read back are those written
#include <cstdio>
#include <fstream>
#include <string>

#include "exr_plugin.hpp"
#include "smash/error.hpp"
#include "smash/pipeline/exr.hpp"
#include "smash/pipeline/framebuffer.hpp"
#include "smash/pipeline/image.hpp"

namespace {

int openexr_mapped() {
    std::ifstream maps("/proc/self/maps");
    for (std::string line; std::getline(maps, line);)
        if (line.find("libsmash_exr") != std::string::npos || line.find("libOpenEXR") != std::string::npos ||
            line.find("libImath") != std::string::npos || line.find("libIex") != std::string::npos)
            return 1;
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2 && argc != 3) {
        std::fprintf(stderr, "usage: smash_exr_plugin_child DIR [PLUGIN]\n");
        return 2;
    }
    using namespace smash::pipeline;
    const std::string dir = argv[1];
    std::printf("start %d\n", openexr_mapped());
    Framebuffer fb(8, 4, 4);
    for (int y = 0; y < fb.height(); ++y)
        for (int x = 0; x < fb.width(); ++x) {
            float* c = fb.color(x, y);
            c[0] = 0.125f * float(x), c[1] = 0.25f * float(y), c[2] = 0.5f, c[3] = 1;
            *fb.depth(x, y) = 0.5f;
        }
    try {
        write_png_preview(dir + "/preview.png", fb);
        std::printf("pipeline %d\n", openexr_mapped());
        if (argc == 3) {
            set_exr_plugin_path_for_test(argv[2]);
            try {
                write_exr(dir + "/refused.exr", fb);
                std::printf("refused nothing\n");
            } catch (const smash::Error& e) {
                std::printf("refused %s\n", e.what());
            }
            set_exr_plugin_path_for_test("");
        }
        ExrOptions o;
        o.half = false;
        write_exr(dir + "/frame.exr", fb, o);
        const ExrImage img = read_exr(dir + "/frame.exr");
        std::printf("exr %d\n", openexr_mapped());
        const bool same = img.width == fb.width() && img.height == fb.height() &&
                          img.rgba == std::vector<float>(fb.color().begin(), fb.color().end());
        std::printf("round trip %s\n", same ? "exact" : "differs");
    } catch (const smash::Error& e) {
        std::printf("error %s\n", e.what());
        return 1;
    }
    return 0;
}
