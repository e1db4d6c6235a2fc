#pragma once
// An allocator for the large per-grain arrays of Particles3D: glibc serves every block of
// 128 KiB or more by its own mmap, so all the arrays then start at the same offset within a
// page and the hot loops' 20-odd streams fall into the same L1 sets (4 KiB aliasing), which
// cost ~20 % of a 62,400-sphere run (issue 15). Blocks of kMinBytes or more start at a
// different 64-byte line of a page each time (a cycling counter: 63 consecutive blocks all
// differ), at most a page more than asked, the original pointer kept just before the block;
// smaller ones are plain operator new. Only addresses change:
// results do not depend on it.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>

namespace mushy::dem3d {

namespace internal {
inline std::atomic<unsigned>& stagger_counter() {
  static std::atomic<unsigned> c{0};
  return c;
}
}  // namespace internal

template <class T>
struct StaggeredAllocator {
  using value_type = T;
  static constexpr std::size_t kMinBytes = 64 * 1024;
  static constexpr std::size_t kLine = 64, kLines = 63;  // starts at 64 … 4032 bytes in a page
  static constexpr std::size_t kPage = 4096;

  StaggeredAllocator() = default;
  template <class U>
  StaggeredAllocator(const StaggeredAllocator<U>&) {}  // NOLINT: rebinding is implicit

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kMinBytes) return static_cast<T*>(::operator new(bytes));
    // Whatever the heap returns (its own mmap at a fixed page offset, or a block of the heap
    // after glibc raised its mmap threshold), the block starts at line `target` of a page.
    auto* raw = static_cast<std::byte*>(::operator new (bytes + kPage, std::align_val_t{kLine}));
    const std::uintptr_t target = kLine * (1 + internal::stagger_counter()++ % kLines);
    std::size_t offset = (target - reinterpret_cast<std::uintptr_t>(raw)) % kPage;
    if (offset < sizeof(std::byte*)) offset += kPage;  // room for the pointer kept before it
    std::byte* block = raw + offset;
    reinterpret_cast<std::byte**>(block)[-1] = raw;
    return reinterpret_cast<T*>(block);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kMinBytes) {
      ::operator delete(p);
      return;
    }
    ::operator delete (reinterpret_cast<std::byte**>(p)[-1], std::align_val_t{kLine});
  }
  friend bool operator==(const StaggeredAllocator&, const StaggeredAllocator&) { return true; }
};

}  // namespace mushy::dem3d
