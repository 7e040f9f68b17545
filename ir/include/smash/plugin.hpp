// Internal: finding and loading smash's plugins, the shared objects that smash's libraries open
// with dlopen on first use (the LLVM backend beside libsmash_jit, OpenEXR I/O beside libsmash_ir),
// so that a process that never needs them never maps them or their dependencies.
#pragma once

#include <string>

namespace smash {

// The directory of the loaded object (program or shared library) whose code or data holds
// `address` ("" when the dynamic loader does not know it).
std::string directory_of(const void* address);

// The directory of libsmash_ir itself: where an installation puts smash's shared libraries and the
// plugins that the static libraries load (smash_pipeline's OpenEXR plugin), and where the build
// tree puts those plugins beside it. Taken from the address of an object inside libsmash_ir, never
// from a function address a program passes, which a non-PIE program resolves to its own PLT.
const std::string& ir_library_directory();

// Where plugin `file` is: `directory`/`file` when it is there (the build tree and an installation
// keep smash's plugins beside the library that loads them), else `file` alone, for the dynamic
// loader's search path.
std::string plugin_path(const std::string& directory, const std::string& file);

// Loads the plugin at `path` (RTLD_NOW | RTLD_LOCAL, never closed: what it returns stays valid
// until the process ends) and returns the address of its symbol `entry`. Throws smash::Error
// naming `what` (the plugin: "smash's OpenEXR plugin"), `path` (and, for a bare name, the
// `directory` it was not in), the loader's cause and the fix: reinstalling smash, whose
// installation puts the plugin beside `beside` (a library's name). Callers keep the entry once
// they have it.
void* load_plugin_entry(const std::string& path, const char* entry, const std::string& what,
                        const std::string& directory, const char* beside);

}  // namespace smash
