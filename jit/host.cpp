#include "host.hpp"

#include <cpuid.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace smash::jit {

namespace {

struct Regs {
    uint32_t a = 0, b = 0, c = 0, d = 0;
};

Regs cpuid(uint32_t leaf, uint32_t subleaf = 0) {
    Regs r;
    if (!__get_cpuid_count(leaf, subleaf, &r.a, &r.b, &r.c, &r.d)) r = {};
    return r;
}

uint64_t xcr0() {
    uint32_t lo = 0, hi = 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    return (uint64_t(hi) << 32) | lo;
}

HostCpu detect() {
    HostCpu h;
    const Regs vendor = cpuid(0);
    char name[13] = {};
    std::memcpy(name, &vendor.b, 4), std::memcpy(name + 4, &vendor.d, 4), std::memcpy(name + 8, &vendor.c, 4);
    const uint32_t max_leaf = vendor.a, max_ext = cpuid(0x80000000).a;
    const Regs l1 = cpuid(1);
    const Regs l7 = max_leaf >= 7 ? cpuid(7, 0) : Regs{};
    const Regs l7_1 = max_leaf >= 7 && l7.a >= 1 ? cpuid(7, 1) : Regs{};
    const Regs xsave = max_leaf >= 0xd ? cpuid(0xd, 1) : Regs{};
    const Regs keylocker = max_leaf >= 0x19 ? cpuid(0x19) : Regs{};
    const Regs avx10 = max_leaf >= 0x24 ? cpuid(0x24) : Regs{};
    const Regs e1 = max_ext >= 0x80000001 ? cpuid(0x80000001) : Regs{};
    const Regs e8 = max_ext >= 0x80000008 ? cpuid(0x80000008) : Regs{};
    const bool osxsave = l1.c & (1u << 27);
    const uint64_t xstate = osxsave ? xcr0() : 0;
    const bool ymm = (xstate & 0x6) == 0x6, zmm = (xstate & 0xe6) == 0xe6;
    h.sse41 = l1.c & (1u << 19);
    h.fma = ymm && (l1.c & (1u << 28)) && (l1.c & (1u << 12));
    h.avx2_fma = h.fma && (l7.b & (1u << 5));
    h.avx512f = zmm && h.avx2_fma && (l7.b & (1u << 16));
    // Leaf 1's EBX (APIC id, logical processor count) differs between the cores of one machine
    // and is left out.
    char text[256];
    std::snprintf(text, sizeof text,
                  "%s-%08x-%08x.%08x-%08x.%08x.%08x-%08x.%08x.%08x.%08x-%08x.%08x.%08x-%08x.%08x.%08x-%016llx", name,
                  l1.a, l1.c, l1.d, l7.b, l7.c, l7.d, l7_1.a, l7_1.b, l7_1.c, l7_1.d, xsave.a, keylocker.b, avx10.b,
                  e1.c, e1.d, e8.b, static_cast<unsigned long long>(xstate));
    h.signature = text;
    if (max_ext >= 0x80000004) {
        char brand[49] = {};
        for (uint32_t i = 0; i < 3; ++i) {
            const Regs r = cpuid(0x80000002 + i);
            std::memcpy(brand + 16 * i, &r, 16);
        }
        std::string b = brand;
        const size_t first = b.find_first_not_of(' '), last = b.find_last_not_of(' ');
        if (first != std::string::npos) h.brand = b.substr(first, last - first + 1);
    }
    if (h.brand.empty()) h.brand = name;
    return h;
}

}  // namespace

const HostCpu& host_cpu_info() {
    static const HostCpu host = detect();
    return host;
}

}  // namespace smash::jit
