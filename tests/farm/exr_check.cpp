// exr_check FILE...: reads each EXR back whole with smash's reader and prints its size and
// header attributes, or why it cannot be read; exit 1 if any cannot. The farm tests' judge of
// "no partial frame", independent of smash-farm's own check.
#include <cstdio>
#include <exception>
#include <smash/pipeline/exr.hpp>

int main(int argc, char** argv) {
    int bad = 0;
    for (int i = 1; i < argc; ++i) {
        try {
            const smash::pipeline::ExrImage img = smash::pipeline::read_exr(argv[i]);
            std::printf("%s: ok %dx%d", argv[i], img.width, img.height);
            for (const auto& [name, value] : img.attributes) std::printf(" %s='%s'", name.c_str(), value.c_str());
            std::printf("\n");
        } catch (const std::exception& e) {
            std::printf("%s: BAD %s\n", argv[i], e.what());
            ++bad;
        }
    }
    return bad ? 1 : 0;
}
