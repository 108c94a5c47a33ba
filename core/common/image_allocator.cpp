#include "common/image_allocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace digihead {

void tuneAllocatorForImages() {
#if defined(__GLIBC__)
  constexpr int kMiB = 1 << 20;
  mallopt(M_MMAP_THRESHOLD, 16 * kMiB);  // frames and pyramids stay on the heap (glibc caps this at 32 MiB)
  mallopt(M_TRIM_THRESHOLD, 256 * kMiB); // and the heap keeps what it has
  mallopt(M_TOP_PAD, 64 * kMiB);         // grows in big steps, not a page at a time
#endif
}

void releaseFreedMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace digihead
