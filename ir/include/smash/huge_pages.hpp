// Transparent huge pages for large buffers that a frame touches for the first time: on the VMs
// smash is measured on, a fresh 4 KiB page costs a 10-17 us fault, and a 1920x1080 frame's buffers
// are ~10 000 of them; 2 MiB pages take one fault each.
#pragma once

#include <sys/mman.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "smash/error.hpp"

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

// n elements of T in fresh anonymous memory, 2 MiB-aligned and advised for huge pages: all
// zero bytes until written (T's value when it is made of numbers), and nothing is touched when it
// is made, so a first frame pays one fault per 2 MiB it writes and none for what it never
// writes. Sized once; to grow, make a new one.
template <class T>
class FreshArray {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                  "FreshArray holds plain numbers and structs of them");

public:
    FreshArray() = default;
    explicit FreshArray(size_t n) : size_(n) {
        if (n == 0) return;
        constexpr size_t huge = size_t(2) << 20;
        const size_t bytes = (n * sizeof(T) + huge - 1) / huge * huge;
        // Over-map by one huge page and trim, so that the array starts on a 2 MiB boundary.
        void* p = ::mmap(nullptr, bytes + huge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED)
            throw Error("cannot map " + std::to_string((bytes + huge) >> 20) + " MiB: " + std::strerror(errno));
        const uintptr_t start = reinterpret_cast<uintptr_t>(p), aligned = (start + huge - 1) & ~uintptr_t(huge - 1);
        if (aligned > start) ::munmap(p, aligned - start);
        if (const size_t tail = start + huge - aligned) ::munmap(reinterpret_cast<void*>(aligned + bytes), tail);
        data_ = reinterpret_cast<T*>(aligned);
        mapped_ = bytes;
        advise_huge_pages(data_, bytes);
    }
    ~FreshArray() {
        if (data_) ::munmap(data_, mapped_);
    }
    FreshArray(FreshArray&& o) noexcept : data_(o.data_), size_(o.size_), mapped_(o.mapped_) {
        o.data_ = nullptr, o.size_ = o.mapped_ = 0;
    }
    FreshArray& operator=(FreshArray&& o) noexcept {
        FreshArray(std::move(o)).swap(*this);
        return *this;
    }
    FreshArray(const FreshArray&) = delete;
    FreshArray& operator=(const FreshArray&) = delete;
    void swap(FreshArray& o) noexcept {
        std::swap(data_, o.data_), std::swap(size_, o.size_), std::swap(mapped_, o.mapped_);
    }

    T* data() { return data_; }
    const T* data() const { return data_; }
    size_t size() const { return size_; }
    T& operator[](size_t i) { return data_[i]; }
    const T& operator[](size_t i) const { return data_[i]; }

private:
    T* data_ = nullptr;
    size_t size_ = 0, mapped_ = 0;
};

using FreshFloats = FreshArray<float>;

}  // namespace smash
