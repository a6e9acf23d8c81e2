// The executables' malloc keeps freed blocks of up to 64 MiB for reuse instead of handing them
// back to the kernel. Each frame allocates and frees the same large buffers (a map's 121^2
// stresses, FFTW's per-execution work arrays); glibc's defaults return them to the system and
// every page is faulted in again on the next frame: 10-12 % of a `stress --from` on the paper
// scene went to page faults (verification/benchmarks/RESULTS.md, session 10). Peak memory is
// unchanged (the blocks are reused, not added to); only the release at the end of a phase waits.
// Linked with common/huge_page_allocation.cpp into the executables (object library).
#include <malloc.h>

namespace {

struct AllocatorTuning {
  AllocatorTuning() {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);   // below: from the heap, reusable
    mallopt(M_TRIM_THRESHOLD, 256 << 20);  // free memory kept at the heap's top
  }
};

const AllocatorTuning tuning;

}  // namespace
