// jemalloc's settings for the fls3d program, read at its first allocation
// (MALLOC_CONF in the environment overrides them).
//
// A solve allocates and frees the same large buffers at every pyramid level
// and Ceres iteration (Jacobians, the normal equations, their factor).
// glibc's malloc returned such buffers to the kernel and faulted them in
// again page by page; jemalloc keeps freed memory for reuse.
//
// No transparent huge pages. They once cut a solve's page faults from 54k
// to 2.6k and its CPU by a fifth (docs/speed.md). On this project's virtual
// machines, though, the kernel prepares each fresh 2 MiB page at a cost
// (init_pages_in_batches, a quarter of a fresh solve's perf samples in one
// run): with thp:always a fresh 512x128 solve spent 0.35-0.56 s in the
// kernel against 0.13-0.21 s without, and took 0.865 of the time per pair
// (20 interleaved solves, 2026-12-24). "default" leaves the choice to the
// system's transparent_hugepage setting ("madvise" there: none).
//
// No separate arena for allocations above 8 MiB (oversize_threshold:0).
// jemalloc returns those to the kernel as soon as they are freed, and
// `label` allocates the same ones for every frame: 633k page faults per 10
// frames with it, 191k without, and 1.5-1.7 s of kernel time against
// 0.6-0.8 s. Freed, they now wait out jemalloc's decay (10 s) like any
// other: `label --threads 2` peaked at 337-445 MB against 299-337 MB; a
// fresh solve is unchanged (171 against 173 MB, the same time per pair).
extern "C" {
// NOLINTNEXTLINE: the name and type are jemalloc's interface.
const char* malloc_conf = "thp:default,oversize_threshold:0";
}
