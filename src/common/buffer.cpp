#include "common/buffer.hpp"

#include <algorithm>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace bsnormal::detail {
namespace {

// The alignment a block of `bytes` gets: the caller's, raised to a huge page for large blocks.
std::size_t alignmentFor(std::size_t bytes, std::size_t alignment) {
    return bytes >= kHugePageBytes ? std::max(alignment, kHugePageBytes) : alignment;
}

}  // namespace

void* allocateBuffer(std::size_t bytes, std::size_t alignment) {
    const std::size_t align = alignmentFor(bytes, alignment);
    void* p = align > __STDCPP_DEFAULT_NEW_ALIGNMENT__ ? ::operator new(bytes, std::align_val_t(align))
                                                       : ::operator new(bytes);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // Only a hint: where it fails (no THP, or not an anonymous mapping) small pages serve, so
    // its result is ignored. The block's whole 2 MiB extents get huge pages, the tail small ones.
    if (align >= kHugePageBytes) madvise(p, bytes / kHugePageBytes * kHugePageBytes, MADV_HUGEPAGE);
#endif
    return p;
}

void releaseBuffer(void* p, std::size_t bytes, std::size_t alignment) noexcept {
    const std::size_t align = alignmentFor(bytes, alignment);
    if (align > __STDCPP_DEFAULT_NEW_ALIGNMENT__) ::operator delete(p, std::align_val_t(align));
    else ::operator delete(p);
}

}  // namespace bsnormal::detail
