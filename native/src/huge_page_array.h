#pragma once
// Internal: room for records a draw call keeps between calls (draw_stamps' stamps), on 2 MB
// pages where the system gives them. A tile reads its stamps from all over a block of tens of
// MB; on 4 KB pages each read missed the TLB about as often as the cache (docs/benchmarks.md).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>

// Under AddressSanitizer the records come from operator new, so that it still sees reads
// past their end.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LIVECANVAS_HUGE_PAGE_ARRAY_NEW 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define LIVECANVAS_HUGE_PAGE_ARRAY_NEW 1
#endif
#if defined(__linux__) && !defined(LIVECANVAS_HUGE_PAGE_ARRAY_NEW)
#define LIVECANVAS_HUGE_PAGE_ARRAY_MMAP 1
#include <sys/mman.h>
#endif

namespace livecanvas {
namespace draw_detail {

// Room for at least count Ts (capacity()), not initialised (T is trivial: every record is
// written before it is read). Throws std::bad_alloc when there is no memory for them.
template <class T>
class HugePageArray {
  static_assert(std::is_trivially_default_constructible_v<T> && std::is_trivially_destructible_v<T>,
                "records in raw memory must be trivial");

 public:
  HugePageArray() = default;
  explicit HugePageArray(std::size_t count) : bytes_(room_for(count)) {
#if defined(LIVECANVAS_HUGE_PAGE_ARRAY_MMAP)
    // A huge page's worth more than asked, so that the records can start on one; the ends
    // beyond them are given back at once.
    void* p = mmap(nullptr, bytes_ + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t aligned = (start + kHuge - 1) / kHuge * kHuge, before = aligned - start;
    if (before > 0) munmap(p, before);
    if (kHuge > before) munmap(reinterpret_cast<void*>(aligned + bytes_), kHuge - before);
    data_ = reinterpret_cast<T*>(aligned);
#if defined(MADV_HUGEPAGE)
    madvise(data_, bytes_, MADV_HUGEPAGE);  // advice only: refused or ignored, 4 KB pages
#endif
#else
    data_ = static_cast<T*>(::operator new(bytes_, std::align_val_t{alignof(T)}));
#endif
  }
  HugePageArray(const HugePageArray&) = delete;
  HugePageArray& operator=(const HugePageArray&) = delete;
  HugePageArray(HugePageArray&& other) noexcept : data_(other.data_), bytes_(other.bytes_) {
    other.data_ = nullptr;
    other.bytes_ = 0;
  }
  HugePageArray& operator=(HugePageArray&& other) noexcept {
    if (this != &other) {
      reset();
      data_ = other.data_, bytes_ = other.bytes_;
      other.data_ = nullptr;
      other.bytes_ = 0;
    }
    return *this;
  }
  ~HugePageArray() { reset(); }

  T* get() const { return data_; }
  // How many Ts fit: count, or more where the memory is whole huge pages.
  std::size_t capacity() const { return data_ ? bytes_ / sizeof(T) : 0; }
  // Gives the memory back (the array then holds none).
  void reset() {
    if (!data_) return;
#if defined(LIVECANVAS_HUGE_PAGE_ARRAY_MMAP)
    munmap(data_, bytes_);
#else
    ::operator delete(data_, std::align_val_t{alignof(T)});
#endif
    data_ = nullptr;
    bytes_ = 0;
  }

 private:
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  // Whole huge pages where they are mapped; exactly count Ts from operator new, so that
  // AddressSanitizer sees a read one past the last.
  static std::size_t room_for(std::size_t count) {
    const std::size_t bytes = std::max<std::size_t>(count, 1) * sizeof(T);
#if defined(LIVECANVAS_HUGE_PAGE_ARRAY_MMAP)
    return (bytes + kHuge - 1) / kHuge * kHuge;
#else
    return bytes;
#endif
  }
  T* data_ = nullptr;
  std::size_t bytes_ = 0;
};

}  // namespace draw_detail
}  // namespace livecanvas
