// Links the installed smash, shades one lane and writes and reads back an EXR: proves the package
// (CMake config or smash.pc) is complete without OpenEXR's development files, that the installed
// OpenEXR plugin is found beside the installed libraries, and that the headers and library carry
// the version they were built as (EXPECTED_VERSION). argv[1]: the EXR file to write.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <smash/smash.hpp>

int main(int argc, char** argv) {
    using namespace smash;
    const std::string from_macros = std::to_string(SMASH_VERSION_MAJOR) + "." + std::to_string(SMASH_VERSION_MINOR) +
                                    "." + std::to_string(SMASH_VERSION_PATCH);
    if (from_macros != EXPECTED_VERSION || std::strcmp(SMASH_VERSION_STRING, EXPECTED_VERSION) != 0 ||
        std::strcmp(version(), EXPECTED_VERSION) != 0) {
        std::fprintf(stderr, "consumer: version macros %s (%s), library %s, expected %s\n", from_macros.c_str(),
                     SMASH_VERSION_STRING, version(), EXPECTED_VERSION);
        return 1;
    }
    SmShader s = SmBeginShader(0, "consumer");
    {
        SmInputParam2f x;
        SmOutputParam1f o;
        o = length(x);
    }
    SmEndShader();
    ShaderKernel k = s.compile();
    float a[] = {3}, b[] = {4}, r[1];
    const float* in[] = {a, b};
    float* out[] = {r};
    k.run(in, out, 1, nullptr);
    if (r[0] != 5.0f) {
        std::fprintf(stderr, "consumer: length(3, 4) = %g\n", r[0]);
        return 1;
    }
    if (argc != 2) {
        std::fprintf(stderr, "usage: consumer FILE.exr\n");
        return 2;
    }
    try {
        pipeline::Framebuffer fb(4, 2, 4);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 4; ++x) {
                float* c = fb.color(x, y);
                c[0] = float(x), c[1] = float(y), c[2] = 0.25f, c[3] = 1;
            }
        pipeline::ExrOptions o;
        o.half = false;
        pipeline::write_exr(argv[1], fb, o);
        const pipeline::ExrImage img = pipeline::read_exr(argv[1]);
        if (img.rgba != std::vector<float>(fb.color().begin(), fb.color().end())) {
            std::fprintf(stderr, "consumer: %s read back differs from what was written\n", argv[1]);
            return 1;
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "consumer: %s\n", e.what());
        return 1;
    }
    return 0;
}
