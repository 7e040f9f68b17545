// The preinit stamp of report.hpp. An executable's DT_PREINIT_ARRAY runs after the dynamic loader
// has loaded and relocated everything and before any shared library's initialisers (ELF gABI), so
// it splits "library load" from "static init" without touching the libraries.
#include <time.h>

#include "report.hpp"

namespace {

int64_t stamp_ns = 0;

void stamp(int, char**, char**) {
    // clock_gettime rather than steady_clock: libstdc++ has not run its initialisers yet.
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    stamp_ns = int64_t(t.tv_sec) * 1000000000 + t.tv_nsec;
}

__attribute__((section(".preinit_array"), used)) void (*const preinit_entry)(int, char**, char**) = &stamp;

}  // namespace

int64_t smash::startup::preinit_ns() { return stamp_ns; }
