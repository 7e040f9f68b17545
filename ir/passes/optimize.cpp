#include <cstdio>
#include <cstdlib>

#include "smash/env.hpp"
#include "smash/ir/passes.hpp"
#include "smash/ir/printer.hpp"
#include "smash/ir/verify.hpp"

namespace smash::ir {

// Order: folding exposes identities for simplify (x * (2 - 1)), simplify leaves duplicates for
// CSE, and DCE last removes everything the earlier passes orphaned.
void optimize(Program& p) {
    const bool dump = env_switch("SMASH_DUMP_IR", false);
    auto step = [&](const char* name, void (*pass)(Program&)) {
        pass(p);
        if (dump) std::fprintf(stderr, "; after %s\n%s\n", name, print(p).c_str());
    };
    verify(p);
    if (dump) std::fprintf(stderr, "; captured\n%s\n", print(p).c_str());
    step("fold_constants", fold_constants);
    step("simplify", simplify);
    step("eliminate_common_subexpressions", eliminate_common_subexpressions);
    step("eliminate_dead_code", eliminate_dead_code);
    verify(p);
}

}  // namespace smash::ir
