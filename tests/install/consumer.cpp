// Links the installed smash and shades one lane: proves the package (CMake config or smash.pc) is
// complete, and that its headers and library carry the version it was built as (EXPECTED_VERSION).
#include <cstdio>
#include <cstring>
#include <string>

#include <smash/smash.hpp>

int main() {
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
    return 0;
}
