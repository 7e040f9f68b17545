// Internal: the host CPU as the kernels depend on it, read with CPUID (no LLVM: a process whose
// kernels all come from the disk cache never loads LLVM).
#pragma once

#include <string>

namespace smash::jit {

struct HostCpu {
    bool sse41 = false;     // 4-lane kernels
    bool avx2_fma = false;  // 8-lane kernels: AVX2 and FMA, with the OS saving the YMM state
    bool fma = false;       // FMA with the YMM state saved: 4-lane kernels fuse mul_add where it is
    bool avx512f = false;   // 16-lane kernels: AVX-512F, with the OS saving the ZMM and mask state
    // Everything CPUID says that can change LLVM's code for this CPU: vendor, family, model and
    // stepping, the feature words of leaves 1, 7, 0xD, 0x19, 0x24, 0x80000001 and 0x80000008, and
    // the state the OS saves (XCR0), as hex. Hosts with one signature get the same kernels: it is
    // the CPU in the kernel cache's key.
    std::string signature;
    std::string brand;  // the processor's brand string, for messages ("AMD EPYC 9B45")
};

const HostCpu& host_cpu_info();

}  // namespace smash::jit
