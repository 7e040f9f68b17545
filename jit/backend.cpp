#include "backend.hpp"

#include <atomic>
#include <mutex>

#include "build_id.hpp"
#include "smash/error.hpp"
#include "smash/plugin.hpp"

namespace smash::jit {

namespace {

std::atomic<Backend*> g_backend{nullptr};

// This library's directory, where the plugin is looked for first.
const std::string& jit_directory() {
    static const std::string dir = directory_of(reinterpret_cast<const void*>(&backend_build_id));
    return dir;
}

// Where the plugin is: beside this library when it is there, else by name for the dynamic loader.
const std::string& backend_path() {
    static const std::string path = plugin_path(jit_directory(), SMASH_JIT_BACKEND_FILE);
    return path;
}

}  // namespace

Backend& backend() {
    if (Backend* b = g_backend.load(std::memory_order_acquire)) return *b;
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    if (Backend* b = g_backend.load(std::memory_order_relaxed)) return *b;
    BackendEntry entry = nullptr;
    try {
        entry = reinterpret_cast<BackendEntry>(load_plugin_entry(
            backend_path(), SMASH_JIT_BACKEND_ENTRY, "smash's LLVM backend", jit_directory(), "libsmash_jit.so"));
    } catch (const Error& e) {
        throw Error(std::string("JIT: cannot compile a kernel: ") + e.what());
    }
    Backend* b = entry();
    g_backend.store(b, std::memory_order_release);
    return *b;
}

const std::string& backend_build_id() {
    static const std::string id = build_id_of_file(backend_path());
    return id;
}

}  // namespace smash::jit
