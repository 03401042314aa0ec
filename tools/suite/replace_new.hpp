// Every replaceable global allocation and deallocation function ([new.delete]: ordinary, array,
// aligned and nothrow forms), forwarding to two functions that the program defines:
//
//   void* countedAllocate(std::size_t size, std::size_t alignment) noexcept;  // nullptr on failure
//   void countedRelease(void* p) noexcept;                                    // p may be nullptr
//
// (alignment 0: the default one). For test and benchmark programs that count their heap: include
// this header in exactly one translation unit of the program, since it defines the operators.
// Replacing every form matters: a sanitizer's or the library's own form must never pair with these.

#pragma once

#include <cstddef>
#include <new>

void* countedAllocate(std::size_t size, std::size_t alignment) noexcept;
void countedRelease(void* p) noexcept;

namespace bsnormal::suite::detail {
inline void* countedOrThrow(std::size_t size, std::size_t alignment) {
    if (void* p = countedAllocate(size, alignment)) return p;
    throw std::bad_alloc();
}
}  // namespace bsnormal::suite::detail

void* operator new(std::size_t size) { return bsnormal::suite::detail::countedOrThrow(size, 0); }
void* operator new[](std::size_t size) { return bsnormal::suite::detail::countedOrThrow(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return bsnormal::suite::detail::countedOrThrow(size, std::size_t(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return bsnormal::suite::detail::countedOrThrow(size, std::size_t(a)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return countedAllocate(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return countedAllocate(size, 0); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept { return countedAllocate(size, std::size_t(a)); }
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept { return countedAllocate(size, std::size_t(a)); }
void operator delete(void* p) noexcept { countedRelease(p); }
void operator delete[](void* p) noexcept { countedRelease(p); }
void operator delete(void* p, std::size_t) noexcept { countedRelease(p); }
void operator delete[](void* p, std::size_t) noexcept { countedRelease(p); }
void operator delete(void* p, std::align_val_t) noexcept { countedRelease(p); }
void operator delete[](void* p, std::align_val_t) noexcept { countedRelease(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { countedRelease(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { countedRelease(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { countedRelease(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { countedRelease(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { countedRelease(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { countedRelease(p); }
