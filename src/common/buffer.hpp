#pragma once
// The build's arrays: std::vector with an allocator that puts large blocks on transparent huge
// pages where the system has them.
//
// Why: a build touches each of its large arrays once or twice, and with 4 KiB pages the first
// touch of every page is a page fault. At a million faces those faults took a third of BSpline's
// build time on the project's test machine (perf; docs/method.md, "The parallel build and
// refits"). Blocks of kHugePageBytes or more are aligned to it and advised MADV_HUGEPAGE, as
// Embree advises its BVH memory (common/sys/alloc.cpp, os_advise): one fault then maps 2 MiB.
// Where the advice is not available, or huge pages are off, it is an aligned operator new.

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace bsnormal::detail {

/// The block size from which buffers are huge-page aligned and advised (2 MiB, x86-64's and
/// AArch64's common huge page).
inline constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;

/// operator new of `bytes` aligned to `alignment` (and to kHugePageBytes, advised, from that size
/// on); throws std::bad_alloc. Release with releaseBuffer and the same arguments.
void* allocateBuffer(std::size_t bytes, std::size_t alignment);
void releaseBuffer(void* p, std::size_t bytes, std::size_t alignment) noexcept;

template <class T>
struct BufferAllocator {
    using value_type = T;
    BufferAllocator() noexcept = default;
    template <class U>
    BufferAllocator(const BufferAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocateBuffer(n * sizeof(T), alignof(T))); }
    void deallocate(T* p, std::size_t n) noexcept { releaseBuffer(p, n * sizeof(T), alignof(T)); }
    /// Default-initializes, as `new U` does: Buffer<T>(n) and resize(n) leave trivial elements
    /// unwritten (the parallel loop that fills them touches their pages first, on its own thread,
    /// instead of a memset on the calling thread); a value, Buffer<T>(n, x), still fills.
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <class U>
    bool operator==(const BufferAllocator<U>&) const noexcept {
        return true;
    }
};

/// A build array (also the field's records): a std::vector on BufferAllocator.
template <class T>
using Buffer = std::vector<T, BufferAllocator<T>>;

}  // namespace bsnormal::detail
