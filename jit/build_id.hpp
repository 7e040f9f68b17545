// Internal: the GNU build id of a shared library, loaded or on disk: what the kernel cache's key
// records of smash's own code.
#pragma once

#include <string>

namespace smash::jit {

// "build-id <hex>" of the loaded object holding `address`; else "sha256 <hex>" of its file.
std::string build_id_of_loaded(const void* address);
// The same for a file, read without loading it ("" if it cannot be read).
std::string build_id_of_file(const std::string& path);

}  // namespace smash::jit
