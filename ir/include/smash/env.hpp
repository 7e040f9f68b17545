// smash's switches in the environment (SMASH_DUMP_IR, SMASH_CACHE, ...), read as values: 1, on,
// true, yes turn one on; 0, off, false, no turn it off (any case); unset or empty leaves the
// default. Anything else is ignored with one line on stderr (once per variable and value) naming
// the variable and the values it takes, so that SMASH_DUMP_IR=0 is off and a typo is not
// silently taken as "on".
#pragma once

#include <optional>

namespace smash {

std::optional<bool> env_switch(const char* name);
// The switch, or `fallback` when it is unset, empty or not a value above.
inline bool env_switch(const char* name, bool fallback) { return env_switch(name).value_or(fallback); }

}  // namespace smash
