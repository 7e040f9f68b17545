// Prefetching for a write: the lines a loop is about to store to, asked for in the state that
// lets the core write them (PREFETCHW), so that taking them from another core's cache overlaps
// instead of stalling each first store. On the VMs smash is measured on, the two virtual CPUs
// may sit on different dies, where a line the other one read last costs several times an L3 hit
// to write.
#pragma once

#include <cstddef>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace smash::pipeline::detail {

// Whether the CPU has PREFETCHW (CPUID 0x80000001 ECX bit 8; older CPUs may fault on it).
inline bool has_prefetchw() {
#if defined(__x86_64__) || defined(__i386__)
    static const bool yes = [] {
        unsigned a, b, c, d;
        return __get_cpuid(0x80000001u, &a, &b, &c, &d) && (c & (1u << 8));
    }();
    return yes;
#else
    return false;
#endif
}

// Every line of [p, p + bytes), for a write; nothing where the CPU has no PREFETCHW.
inline void prefetch_for_write(const void* p, size_t bytes) {
#if defined(__x86_64__) || defined(__i386__)
    if (!has_prefetchw()) return;
    const char* q = static_cast<const char*>(p);
    for (size_t o = 0; o < bytes; o += 64) asm volatile("prefetchw %0" ::"m"(q[o]));
#else
    (void)p, (void)bytes;
#endif
}

}  // namespace smash::pipeline::detail
