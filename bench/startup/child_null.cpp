// startup_null: an empty program, so that the parent can subtract what spawning any process costs
// (fork/exec, the loader, libc and libstdc++) from the renderers' start-up.
#include "report.hpp"

int main() {
    smash::startup::report_process_start(smash::startup::now_ns());
    return 0;
}
