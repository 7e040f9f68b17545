// Transparent huge pages for large buffers that a frame touches for the first time: on the VMs
// smash is measured on, a fresh 4 KiB page costs a 10-17 us fault, and a 1920x1080 frame's buffers
// are ~10 000 of them; 2 MiB pages take one fault each.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace smash {

// Advises the kernel to back the 2 MiB-aligned interior of [p, p + bytes) with huge pages (the
// ends, and buffers under 2 MiB, stay on small pages). Advice only: it may be refused. Call it
// before the memory is first touched.
inline void advise_huge_pages(void* p, size_t bytes) {
#ifdef MADV_HUGEPAGE
    constexpr uintptr_t huge = uintptr_t(2) << 20;
    const uintptr_t begin = reinterpret_cast<uintptr_t>(p), end = begin + bytes;
    const uintptr_t first = (begin + huge - 1) & ~(huge - 1), last = end & ~(huge - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
    (void)p, (void)bytes;
#endif
}

// Reserves room for n elements and advises it, before assign() or resize() first touches it. A
// vector that already has the room is left alone (its pages are touched already).
template <class T>
void reserve_huge(std::vector<T>& v, size_t n) {
    if (v.capacity() >= n) return;
    std::vector<T>().swap(v);  // free the old room first: its pages are no use to the new one
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
}

}  // namespace smash
