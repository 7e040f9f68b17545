// Internal: kernels shown to GDB through its JIT interface (gdb's "JIT Compilation Interface":
// a descriptor it watches and a function it breaks in, found by their names in this library).
// SMASH_DEBUG_JIT=1 makes the loader register every kernel it links; GDB then names the kernel's
// code, breaks in it (`break 'phong0.vs.w16.accurate'`) and unwinds through it. Kernels carry no
// line tables: GDB shows their machine code, not a source.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace smash::jit {

// Registers a copy of the relocatable ELF `object`, already checked and linked by the loader,
// with section i at `addresses[i]` (0: not loaded) and its global function `symbol` renamed `name`.
// The debugger forgets it when the returned handle is destroyed (before the code is unmapped).
std::shared_ptr<void> register_with_debugger(std::string_view object, const std::vector<uint64_t>& addresses,
                                             const std::string& symbol, const std::string& name);

// Copies of the objects registered now, newest first: what a debugger reads (for tests).
std::vector<std::string> debugger_objects();

}  // namespace smash::jit
