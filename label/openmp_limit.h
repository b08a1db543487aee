// Keeps SuiteSparse's OpenMP threads from oversubscribing a worker pool
// that solves with --linear_solver sparse_normal_cholesky (the default,
// Eigen's Cholesky, uses no OpenMP).
//
// CHOLMOD (SuiteSparse 5, Debian 12; Ceres's sparse Cholesky) runs parts of
// every supernodal factorization on a team of 4 OpenMP threads fixed at its
// compile time, whatever OMP_NUM_THREADS says. With one labelling worker per
// core that puts 4 threads per core in barriers; capped at one thread, the
// pool spends less CPU time and switches context far less, with
// bit-identical labels (docs/measurements.md, "Labelling throughput").
// libgomp reads OMP_THREAD_LIMIT only when it is loaded, so the cap needs a
// restart of the process with that variable set.
#ifndef FLS3D_LABEL_OPENMP_LIMIT_H_
#define FLS3D_LABEL_OPENMP_LIMIT_H_

#include <string>
#include <vector>

namespace fls3d {

// Unless OMP_THREAD_LIMIT is already set (by the user, or by an earlier
// call), sets it to 1 and re-executes this program (/proc/self/exe) with
// `argv`; returns only when it does not (variable already set, or exec
// failed, in which case the run goes on unchanged). Call before starting
// any thread.
void RestartWithOpenMpThreadLimit(const std::vector<std::string>& argv);

}  // namespace fls3d

#endif  // FLS3D_LABEL_OPENMP_LIMIT_H_
