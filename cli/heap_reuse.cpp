#include "heap_reuse.hpp"

#include <cstdlib>  // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cli {

void keep_freed_heap_for_reuse() {
#if defined(__GLIBC__)
  // A batch calibrates unit after unit, each growing the heap by a few
  // hundred kB and freeing it again. With glibc's default pad the freed top
  // goes back to the kernel each time and is faulted in again by the next
  // unit: about 60 page faults per small unit, a quarter of the batch's CPU,
  // and with two threads the faults contend in the kernel. A 4 MiB pad keeps
  // that memory in the heap (the peak resident set does not change: the
  // pages kept are the ones the next unit touches anyway). The figures are
  // in docs/performance.md, "Batch".
  mallopt(M_TOP_PAD, 4 << 20);
#endif
}

}  // namespace cli
