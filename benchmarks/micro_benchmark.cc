// Micro-benchmarks of the pieces a solve and an evaluation are made of, on
// one noise-free 512x128 w_x triplet (bench_sequence.h):
//   BM_WarpImage            Algorithm 1 over a full image (WarpImage)
//   BM_CostEvaluation       one cost evaluation of an Eq. 15-17 problem
//   BM_JacobianEvaluation   one residual + Jacobian evaluation
//   BM_EvalMetrics          MAE, chamfer distance and f-scores of one frame
//
//   build/benchmarks/bench_micro [--benchmark_filter=Jacobian]
//
// The cost benchmarks take the solver's own problem (ElevationObjective with
// the default options) at the ground-truth elevations. One evaluation =
// refresh the warp cache (its threads, as in a solve), then evaluate every
// residual block (functor and loss) through Ceres on one thread; the
// Jacobian variant also asks for each block's Jacobian. Blocks are
// evaluated one by one because ceres::Problem::Evaluate adds a per-call
// program setup that a solve's iterations do not pay; a Problem::Evaluate
// checks the total once.
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <memory>

#include "benchmarks/bench_sequence.h"
#include "eval/frame_metrics.h"
#include "solver/elevation_objective.h"
#include "solver/elevation_solver.h"
#include "solver/inverse_warp.h"

namespace fls3d {
namespace {

constexpr int kRows = 512, kCols = 128;

const LoadedTriplet& Triplet() {
  static const std::unique_ptr<LoadedTriplet> triplet =
      LoadFirstTriplet(SimulatedWxSequence(kRows, kCols));
  return *triplet;
}

void BM_WarpImage(benchmark::State& state) {
  const LoadedTriplet& t = Triplet();
  const InverseWarp warp(*t.sonar,
                         t.data.problem.sources[0].source_from_target);
  Image synthetic;
  Mask valid;
  for (auto _ : state) {
    WarpImage(warp, t.data.problem.sources[0].image, t.data.truth_elevation_rad,
              &synthetic, &valid);
    benchmark::DoNotOptimize(synthetic.data());
  }
  state.counters["pixels"] = double(kRows) * kCols;
}
BENCHMARK(BM_WarpImage)->Unit(benchmark::kMillisecond);

// The solver's problem of one frame (ElevationObjective, default options)
// at the ground-truth elevations of the mask pixels.
class FrameProblem {
 public:
  explicit FrameProblem(const LoadedTriplet& t) {
    const ElevationProblemData& data = t.data.problem;
    const double bound = t.sonar->max_elevation_rad();
    UnknownIndex index(data.target.rows(), data.target.cols());
    std::vector<double> phi;
    for (size_t p = 0; p < data.mask.size(); ++p) {
      const double truth = t.data.truth_elevation_rad.data()[p];
      if (!data.mask[p] || !std::isfinite(truth)) continue;
      index.Add(p);
      phi.push_back(std::min(std::max(truth, -bound), bound));
    }
    objective_ = std::make_unique<ElevationObjective>(
        ElevationSolverOptions(), data, std::move(index), std::move(phi));
    for (const auto* blocks :
         {&objective_->data_blocks(), &objective_->smoothness_blocks()}) {
      blocks_.insert(blocks_.end(), blocks->begin(), blocks->end());
    }
    for (ceres::ResidualBlockId id : blocks_) {
      const ceres::CostFunction* cost =
          objective_->problem().GetCostFunctionForResidualBlock(id);
      CHECK_LE(cost->num_residuals(), kMaxResiduals);
      CHECK_LE(cost->parameter_block_sizes().size(), size_t(kMaxParameters));
    }
    double ceres_cost = 0.0;
    CHECK(objective_->problem().Evaluate(ceres::Problem::EvaluateOptions(),
                                         &ceres_cost, nullptr, nullptr,
                                         nullptr));
    const double cost = Evaluate(false);
    CHECK_NEAR(cost, ceres_cost, 1e-9 * ceres_cost);
  }

  // The total cost at the current elevations; with `jacobians` every block
  // also writes its Jacobian (each parameter block holds one φ).
  double Evaluate(bool jacobians) {
    objective_->cache().Update();
    double residuals[kMaxResiduals];
    double jacobian[kMaxParameters][kMaxResiduals];
    double* jacobian_ptrs[kMaxParameters];
    for (int k = 0; k < kMaxParameters; ++k) jacobian_ptrs[k] = jacobian[k];
    double total = 0.0;
    for (ceres::ResidualBlockId id : blocks_) {
      double cost = 0.0;
      CHECK(objective_->problem()
                .EvaluateResidualBlockAssumingParametersUnchanged(
                    id, /*apply_loss_function=*/true, &cost, residuals,
                    jacobians ? jacobian_ptrs : nullptr));
      total += cost;
    }
    return total;
  }
  int num_parameters() const {
    return static_cast<int>(objective_->phi().size());
  }
  int num_residual_blocks() const { return static_cast<int>(blocks_.size()); }

 private:
  static constexpr int kMaxResiduals = 32;
  static constexpr int kMaxParameters = 9;
  std::unique_ptr<ElevationObjective> objective_;
  std::vector<ceres::ResidualBlockId> blocks_;
};

FrameProblem& Problem() {
  static FrameProblem problem(Triplet());
  return problem;
}

void EvaluationBenchmark(benchmark::State& state, bool jacobians) {
  FrameProblem& problem = Problem();
  for (auto _ : state) benchmark::DoNotOptimize(problem.Evaluate(jacobians));
  state.counters["parameters"] = problem.num_parameters();
  state.counters["residual_blocks"] = problem.num_residual_blocks();
}
void BM_CostEvaluation(benchmark::State& state) {
  EvaluationBenchmark(state, false);
}
void BM_JacobianEvaluation(benchmark::State& state) {
  EvaluationBenchmark(state, true);
}
BENCHMARK(BM_CostEvaluation)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_JacobianEvaluation)->Unit(benchmark::kMillisecond)->UseRealTime();

// The truth with a smooth error of up to 5 mrad as the prediction.
void BM_EvalMetrics(benchmark::State& state) {
  const LoadedTriplet& t = Triplet();
  const Image& truth = t.data.truth_elevation_rad;
  Image predicted = truth;
  for (int i = 0; i < kRows; ++i) {
    for (int j = 0; j < kCols; ++j) {
      predicted(i, j) += 0.005f * std::sin(0.05f * i) * std::cos(0.1f * j);
    }
  }
  FrameMetrics metrics;
  for (auto _ : state) {
    std::string error;
    CHECK(EvaluateFrame(*t.sonar, "bench", predicted, truth, EvalOptions(),
                        &metrics, &error))
        << error;
  }
  state.counters["points"] = metrics.cloud.num_truth_points;
  state.counters["fscore_3mm"] = metrics.cloud.fscores[1].fscore;
}
BENCHMARK(BM_EvalMetrics)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fls3d

BENCHMARK_MAIN();
