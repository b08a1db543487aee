// A deterministic parallel-for over [0, n): items are handed out by an atomic
// counter, and each item's work must write only its own outputs, so results
// never depend on the thread count or scheduling.
#ifndef FLS3D_DATASETS_PARALLEL_H_
#define FLS3D_DATASETS_PARALLEL_H_

#include <functional>

namespace fls3d {

// The thread count to use: `requested` if > 0, else the number of cores.
int ResolveThreadCount(int requested);

void ParallelFor(int n, int num_threads, const std::function<void(int)>& body);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_PARALLEL_H_
