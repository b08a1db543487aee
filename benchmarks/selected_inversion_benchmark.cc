// The diagnose issue's speed goal for selected inversion: diag((JᵀJ)⁻¹) of
// an elevation problem (one parameter per pixel; data diagonal plus a 4- or
// 8-neighbour smoothness stencil) at 128x32, 256x64 and 512x128 in about a
// second at the largest size, on 2 cores.
//
//   build/benchmarks/bench_selected_inversion [--benchmark_filter=512]
//
// Reported: the median of 5 repetitions of the whole call, and of its two
// parts (ordering + factorization, Takahashi sweep), plus the factor's nnz.
#include <benchmark/benchmark.h>
#include <glog/logging.h>

#include <random>
#include <vector>

#include "solver/selected_inversion.h"

namespace fls3d {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// JᵀJ with a data row per pixel and a smoothness row per neighbour pair;
// random positive weights (the pattern, not the values, sets the cost).
SparseMatrix GridNormalMatrix(int rows, int cols, bool eight_neighbours) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> weight(0.1, 1.0);
  std::vector<Eigen::Triplet<double>> j;
  int residual = 0;
  auto index = [cols](int r, int c) { return r * cols + c; };
  std::vector<std::pair<int, int>> steps = {{0, 1}, {1, 0}};
  if (eight_neighbours) steps.insert(steps.end(), {{1, 1}, {1, -1}});
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      j.emplace_back(residual++, index(r, c), weight(rng));
      for (const auto& [dr, dc] : steps) {
        const int r2 = r + dr, c2 = c + dc;
        if (r2 >= rows || c2 < 0 || c2 >= cols) continue;
        const double w = weight(rng);
        j.emplace_back(residual, index(r, c), w);
        j.emplace_back(residual++, index(r2, c2), -w);
      }
    }
  }
  SparseMatrix jacobian(residual, rows * cols);
  jacobian.setFromTriplets(j.begin(), j.end());
  return SparseMatrix(jacobian.transpose() * jacobian);
}

void BM_InverseDiagonal(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  const bool eight = state.range(2) == 8;
  const SparseMatrix h = GridNormalMatrix(rows, cols, eight);
  SelectedInversionResult result;
  double factorization = 0.0, inversion = 0.0;
  for (auto _ : state) {
    CHECK(InverseDiagonal(h, SelectedInversionOptions(), &result))
        << result.message;
    factorization += result.factorization_seconds;
    inversion += result.inversion_seconds;
    benchmark::DoNotOptimize(result.diagonal.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["parameters"] = static_cast<double>(h.rows());
  state.counters["H_nnz"] = static_cast<double>(h.nonZeros());
  state.counters["factor_nnz"] = static_cast<double>(result.factor_nonzeros);
  state.counters["factorize_s"] = factorization / n;
  state.counters["takahashi_s"] = inversion / n;
}
BENCHMARK(BM_InverseDiagonal)
    ->ArgNames({"rows", "cols", "stencil"})
    ->Args({128, 32, 4})
    ->Args({128, 32, 8})
    ->Args({256, 64, 4})
    ->Args({256, 64, 8})
    ->Args({512, 128, 4})
    ->Args({512, 128, 8})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace fls3d

BENCHMARK_MAIN();
