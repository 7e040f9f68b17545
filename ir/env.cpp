#include "smash/env.hpp"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <string>

namespace smash {

std::optional<bool> env_switch(const char* name) {
    const char* v = std::getenv(name);
    if (!v || !*v) return std::nullopt;
    std::string s = v;
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (s == "1" || s == "on" || s == "true" || s == "yes") return true;
    if (s == "0" || s == "off" || s == "false" || s == "no") return false;
    // Switches are read at every compile or load: the line is written once per variable and value.
    static std::mutex mutex;
    static std::set<std::string> warned;
    std::lock_guard lock(mutex);
    if (warned.insert(std::string(name) + "=" + v).second)
        std::fprintf(stderr, "smash: %s='%s' is not 1, on, true, yes, 0, off, false or no; ignored\n", name, v);
    return std::nullopt;
}

}  // namespace smash
