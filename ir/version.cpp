#include "smash/version.hpp"

namespace smash {

// Compiled into the library, so that it reports the library's version even to a program built
// against another release's headers.
const char* version() noexcept { return SMASH_VERSION_STRING; }

}  // namespace smash
