// SPDX-License-Identifier: MIT
// Storage for bulk data (pixel strips, whole maps, kernel tables): cache-line aligned, and
// from 2 MiB up backed by transparent huge pages where the system offers them.
//
// Why (measured with bench_kernel and the row kernel, AMD Zen 4 VM, envmap/latlong_rows.h):
//  * Alignment. The row kernel loads its cos/sin tables and texels as whole 64- and 32-byte
//    vectors. From std::vector<double> (16-byte aligned) three of every four 64-byte loads
//    straddled two cache lines: 64-byte alignment made lmax 4 22 to 23% faster from L2.
//  * Huge pages. The kernel reads each row as four streams, two of them descending. On
//    4 KiB pages a stream crosses a page every 341 float RGB texels; the hardware
//    prefetchers stop at page boundaries and every page is a TLB miss (a two-level walk
//    under virtualisation). On 2 MiB pages the kernel read a 8192x4096 map 21% faster
//    (one thread, lmax 4: 904 -> 1094 Mtexel/s).
//
// BufferAllocator<T> is a std::allocator replacement: every request is aligned to
// kCacheLineBytes; a request of at least kHugePageBytes is aligned to kHugePageBytes,
// rounded up to a whole number of them and advised MADV_HUGEPAGE (Linux, for transparent
// huge pages in "madvise" mode; in "always" mode the advice changes nothing, in "never"
// mode the kernel ignores it). The advice changes only speed and resident size (at most
// 2 MiB more per buffer): values, and everything computed from them, are the same whether
// or not the kernel grants huge pages.
#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace shbake {

/// Every buffer's alignment: a cache line (and the widest vector load, AVX-512).
inline constexpr std::size_t kCacheLineBytes = 64;
/// The huge-page size large requests are aligned and rounded to (x86-64, most AArch64).
inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// `bytes` of storage aligned as described above. Throws std::bad_alloc when the memory is
/// not there.
void* allocate_buffer(std::size_t bytes);
/// Releases storage from allocate_buffer(bytes) (the same `bytes`).
void deallocate_buffer(void* p, std::size_t bytes) noexcept;
/// Whether allocate_buffer advises huge pages for a request of `bytes` on this system.
bool advises_huge_pages(std::size_t bytes) noexcept;

template <class T>
struct BufferAllocator {
  using value_type = T;
  static_assert(alignof(T) <= kCacheLineBytes, "BufferAllocator aligns to a cache line");

  BufferAllocator() noexcept = default;
  template <class U>
  BufferAllocator(const BufferAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocate_buffer(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { deallocate_buffer(p, n * sizeof(T)); }

  template <class U>
  bool operator==(const BufferAllocator<U>&) const noexcept {
    return true;
  }
};

/// A vector of bulk data with BufferAllocator's alignment and huge-page advice.
template <class T>
using Buffer = std::vector<T, BufferAllocator<T>>;

/// A fixed number of trivially copyable T in allocate_buffer's storage, left
/// uninitialised: every element must be written before it is read. For large arrays
/// that parallel code fills: a fresh page costs its first writer a fault and a clear
/// (about 0.5 ms per MiB on the virtual machines measured), and here that writer is the
/// thread that fills it, not one std::vector constructor zeroing everything in advance.
template <class T>
class RawBuffer {
  static_assert(std::is_trivially_copyable_v<T> && alignof(T) <= kCacheLineBytes);

 public:
  RawBuffer() noexcept = default;
  explicit RawBuffer(std::size_t n) : size_(n), data_(n == 0 ? nullptr : static_cast<T*>(allocate_buffer(n * sizeof(T)))) {}
  RawBuffer(RawBuffer&& o) noexcept : size_(std::exchange(o.size_, 0)), data_(std::exchange(o.data_, nullptr)) {}
  RawBuffer& operator=(RawBuffer&& o) noexcept {
    std::swap(size_, o.size_);
    std::swap(data_, o.data_);
    return *this;
  }
  RawBuffer(const RawBuffer&) = delete;
  RawBuffer& operator=(const RawBuffer&) = delete;
  ~RawBuffer() {
    if (data_ != nullptr) deallocate_buffer(data_, size_ * sizeof(T));
  }
  T* data() noexcept { return data_; }
  const T* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }

 private:
  std::size_t size_ = 0;
  T* data_ = nullptr;
};

}  // namespace shbake
