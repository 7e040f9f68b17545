// Internal: smash's own runtime linker for kernel objects (relocatable x86-64 ELF, as LLVM's code
// generator writes them). Kernels from the disk cache are linked by it without loading LLVM, and
// freshly compiled ones by the same code, so every kernel runs from one kind of mapping.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace smash::jit {

struct LoadedCode {
    void* entry = nullptr;       // the address of the symbol asked for
    std::shared_ptr<void> code;  // the mapping: unmapped with the last copy
    size_t mapped_bytes = 0;
};

// Maps the object's allocated sections (code read+execute, constants read-only, data read+write;
// never writable and executable at once), resolves its symbols (its own, and the SLEEF entry
// points and memcpy/memset/memmove it may call), applies its relocations and returns `symbol`'s
// address. Every header, index, offset and relocation is checked before it is used: an object this
// loader cannot link throws smash::Error naming `name` and the cause. Thread-safe.
// SMASH_PERF_MAP=1 appends each function to /tmp/perf-<pid>.map for perf: `symbol` as `name`, the
// others as "<name>:<function>". SMASH_DEBUG_JIT=1 registers the code with GDB (debugger.hpp).
LoadedCode load_object(std::string_view object, const std::string& name, const std::string& symbol);

// Mappings made and not yet freed (tests of the bounded process cache).
size_t live_code();

}  // namespace smash::jit
