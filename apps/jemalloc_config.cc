// jemalloc's settings for the fls3d program, read at its first allocation.
//
// A solve allocates and frees the same large buffers at every pyramid level
// and Ceres iteration (Jacobians, the normal equations, their factor).
// glibc's malloc returns such buffers to the kernel and faults them in
// again page by page: 54k page faults per 512x128 solve, a fifth of its CPU
// on this machine's virtualized page tables. jemalloc keeps freed memory
// for reuse, and with transparent huge pages it maps 2 MiB at a time: 2.6k
// faults, and 20% less CPU per solve (docs/speed.md). The machine's
// transparent_hugepage setting is "madvise"; thp:always makes jemalloc ask
// for huge pages itself. Peak memory grows by about 6%.
extern "C" {
// NOLINTNEXTLINE: the name and type are jemalloc's interface.
const char* malloc_conf = "thp:always,metadata_thp:always";
}
