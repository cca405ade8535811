// SPDX-License-Identifier: MIT
#include "core/buffer.h"

#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace shbake {

bool advises_huge_pages(std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  return bytes >= kHugePageBytes;
#else
  (void)bytes;
  return false;
#endif
}

void* allocate_buffer(std::size_t bytes) {
  if (!advises_huge_pages(bytes)) return ::operator new(bytes, std::align_val_t{kCacheLineBytes});
  if (bytes > static_cast<std::size_t>(-1) - kHugePageBytes) throw std::bad_alloc();
  const std::size_t size = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  void* p = std::aligned_alloc(kHugePageBytes, size);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Advice only: a kernel without transparent huge pages refuses it (EINVAL) and the
  // buffer works on normal pages.
  (void)madvise(p, size, MADV_HUGEPAGE);
#endif
  return p;
}

void deallocate_buffer(void* p, std::size_t bytes) noexcept {
  if (p == nullptr) return;
  if (!advises_huge_pages(bytes)) {
    ::operator delete(p, std::align_val_t{kCacheLineBytes});
    return;
  }
  std::free(p);
}

}  // namespace shbake
