// Internal: the LLVM half of the JIT, a plugin (libsmash_jit_llvm.so) that smash_jit loads with
// dlopen on the first kernel it has to compile. A process whose kernels all come from the disk
// cache never maps LLVM, which takes a process 40-60 ms to load and initialise.
#pragma once

#include <string>

#include "smash/ir/program.hpp"

namespace smash::jit {

class Backend {
public:
    virtual ~Backend() = default;
    virtual const std::string& cpu() const = 0;  // the host CPU as LLVM names it ("znver5")
    // Lowers, optimises and generates the kernel of `p` for `width` lanes: a relocatable ELF object
    // defining the KernelFn `symbol`. `name` names it in dumps and errors. `quick`: the first tier's
    // cheap pipeline (Optimization::Quick). Thread-safe; calls from different threads compile in
    // parallel. Throws smash::Error.
    virtual std::string compile(const ir::Program& p, int width, const std::string& symbol, const std::string& name,
                                bool quick) = 0;
};

// The plugin's one entry point: the process's backend, made on first call.
#define SMASH_JIT_BACKEND_ENTRY "smash_jit_llvm_backend_v1"
using BackendEntry = Backend* (*)();

// The backend, loaded on first use from the directory of libsmash_jit (the build tree and an
// installation keep the two side by side), else from the dynamic loader's search path. Throws
// smash::Error (saying where it looked) when it cannot be loaded.
Backend& backend();
// The GNU build id of the backend's file, read from the file without loading it: the code it
// generates is part of what a cached kernel depends on ("" when the file is not found).
const std::string& backend_build_id();

}  // namespace smash::jit
