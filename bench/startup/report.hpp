// What a startup child tells the parent: one "name value" line per figure on stdout. Instants are
// CLOCK_MONOTONIC nanoseconds (system-wide, so the parent subtracts its own spawn instant), spans
// are milliseconds. The parent parses the same names (startup.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>

namespace smash::startup {

// libstdc++'s steady_clock is CLOCK_MONOTONIC on Linux.
inline int64_t ns_of(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}
inline int64_t now_ns() { return ns_of(std::chrono::steady_clock::now()); }
inline double ms_between(int64_t from_ns, int64_t to_ns) { return double(to_ns - from_ns) * 1e-6; }

inline void report_instant(const char* name, int64_t ns) { std::printf("%s %lld\n", name, (long long)ns); }
inline void report_ms(const char* name, double ms) { std::printf("%s %.4f\n", name, ms); }

// When the dynamic loader had mapped and relocated every library, before their static
// constructors ran (preinit.cpp); 0 where the executable has no preinit stamp.
int64_t preinit_ns();

// The stamps every child prints first: the preinit stamp and main's entry.
inline void report_process_start(int64_t main_ns) {
    report_instant("preinit_ns", preinit_ns());
    report_instant("main_ns", main_ns);
}

}  // namespace smash::startup
