#include "smash/env.hpp"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace smash {

std::optional<bool> env_switch(const char* name) {
    const char* v = std::getenv(name);
    if (!v || !*v) return std::nullopt;
    std::string s = v;
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (s == "1" || s == "on" || s == "true" || s == "yes") return true;
    if (s == "0" || s == "off" || s == "false" || s == "no") return false;
    std::fprintf(stderr, "smash: %s='%s' is not 1, on, true, yes, 0, off, false or no; ignored\n", name, v);
    return std::nullopt;
}

}  // namespace smash
