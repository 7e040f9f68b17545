#include "smash/plugin.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include "smash/error.hpp"

namespace smash {

std::string directory_of(const void* address) {
    Dl_info info{};
    if (!::dladdr(address, &info) || !info.dli_fname || !*info.dli_fname) return "";
    const std::string file = info.dli_fname;
    const size_t slash = file.rfind('/');
    return slash == std::string::npos ? "." : file.substr(0, slash);
}

namespace {
const char g_inside_ir = 0;
}  // namespace

const std::string& ir_library_directory() {
    static const std::string dir = directory_of(&g_inside_ir);
    return dir;
}

std::string plugin_path(const std::string& directory, const std::string& file) {
    if (!directory.empty()) {
        const std::string beside = directory + "/" + file;
        if (::access(beside.c_str(), R_OK) == 0) return beside;
    }
    return file;
}

void* load_plugin_entry(const std::string& path, const char* entry, const std::string& what,
                        const std::string& directory, const char* beside) {
    const std::string fix = std::string("reinstall smash: its installation puts the plugin beside ") + beside;
    // A bare name went to the loader's search path because plugin_path did not find it in `directory`.
    std::string where;
    if (path.find('/') == std::string::npos)
        where = directory.empty() ? std::string(" (the directory of ") + beside + " is unknown)"
                                  : " (not in " + directory + ", beside " + beside + ")";
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = ::dlerror();
        throw Error("cannot load " + what + " '" + path + "'" + where + ": " + (why ? why : "unknown cause") + "; " +
                    fix);
    }
    ::dlerror();
    void* symbol = ::dlsym(handle, entry);
    if (!symbol)
        throw Error("cannot load " + what + " '" + path + "': the file is not that plugin (it has no " + entry + "); " +
                    fix);
    return symbol;
}

}  // namespace smash
