#include "backend.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <mutex>

#include "build_id.hpp"
#include "smash/error.hpp"

namespace smash::jit {

namespace {

std::atomic<Backend*> g_backend{nullptr};

// Where the plugin is: beside this library when it is there, else by name for the dynamic loader.
const std::string& plugin_path() {
    static const std::string path = [] {
        Dl_info info{};
        if (dladdr(reinterpret_cast<void*>(&backend_build_id), &info) && info.dli_fname) {
            std::string dir = info.dli_fname;
            const size_t slash = dir.rfind('/');
            dir = slash == std::string::npos ? "." : dir.substr(0, slash);
            const std::string beside = dir + "/" SMASH_JIT_BACKEND_FILE;
            if (::access(beside.c_str(), R_OK) == 0) return beside;
        }
        return std::string(SMASH_JIT_BACKEND_FILE);
    }();
    return path;
}

}  // namespace

Backend& backend() {
    if (Backend* b = g_backend.load(std::memory_order_acquire)) return *b;
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    if (Backend* b = g_backend.load(std::memory_order_relaxed)) return *b;
    const std::string& path = plugin_path();
    // Never closed: kernels and LLVM's statics stay valid until the process ends.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = ::dlerror();
        throw Error("JIT: cannot load smash's LLVM backend '" + path + "' to compile a kernel: " + (why ? why : "?") +
                    " (it is installed beside libsmash_jit; reinstall smash)");
    }
    auto entry = reinterpret_cast<BackendEntry>(::dlsym(handle, SMASH_JIT_BACKEND_ENTRY));
    if (!entry) throw Error("JIT: '" + path + "' is not smash's LLVM backend (no " SMASH_JIT_BACKEND_ENTRY ")");
    Backend* b = entry();
    g_backend.store(b, std::memory_order_release);
    return *b;
}

const std::string& backend_build_id() {
    static const std::string id = build_id_of_file(plugin_path());
    return id;
}

}  // namespace smash::jit
