// Micro-benchmarks of the pieces a solve and an evaluation are made of, on
// one noise-free 512x128 w_x triplet (bench_sequence.h):
//   BM_WarpImage            Algorithm 1 over a full image (WarpImage)
//   BM_CostEvaluation       one cost evaluation of an Eq. 15-17 problem
//   BM_JacobianEvaluation   one residual + Jacobian (+ gradient) evaluation
//   BM_EvalMetrics          MAE, chamfer distance and f-scores of one frame
//
//   build/benchmarks/bench_micro [--benchmark_filter=Jacobian]
//
// The solver keeps its ceres::Problem inside SolveElevation, so the cost
// benchmarks build the same residual blocks here: per mask pixel with ground
// truth, one PixelDataCost (photometric and constant-elevation SSIM terms of
// every source that sees it) and one SmoothnessStencilCost (Eq. 16 towards
// the next pixel in range and azimuth), with the solver's default weights.
// One evaluation = refresh the warp cache (its threads, as in a solve), then
// every block's cost functor on one thread; the Jacobian variant also asks
// every functor for its Jacobian. This times the functors themselves:
// ceres::Problem::Evaluate would add Ceres's per-call program setup, which
// a solve's iterations do not pay. A ceres::Problem of the same blocks checks
// once that the loop's cost is Ceres's.
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <memory>

#include "benchmarks/bench_sequence.h"
#include "eval/frame_metrics.h"
#include "solver/elevation_solver.h"
#include "solver/inverse_warp.h"
#include "solver/pixel_data_cost.h"
#include "solver/smoothness_cost.h"
#include "solver/warp_cache.h"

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
  std::vector<uint8_t> valid;
  for (auto _ : state) {
    WarpImage(warp, t.data.problem.sources[0].image, t.data.truth_elevation_rad,
              &synthetic, &valid);
    benchmark::DoNotOptimize(synthetic.data());
  }
  state.counters["pixels"] = double(kRows) * kCols;
}
BENCHMARK(BM_WarpImage)->Unit(benchmark::kMillisecond);

// The residual blocks of one frame at the ground-truth elevations, as the
// solver's default (per-pixel) path builds them.
class FrameProblem {
 public:
  explicit FrameProblem(const LoadedTriplet& t) {
    const ElevationProblemData& data = t.data.problem;
    const ElevationSolverOptions defaults;
    const SonarModel& sonar = *t.sonar;
    const double aperture = 2.0 * sonar.max_elevation_rad();
    std::vector<int> index(size_t(kRows) * kCols, -1);
    for (int p = 0; p < kRows * kCols; ++p) {
      const float phi = t.data.truth_elevation_rad.data()[p];
      if (data.mask[p] && std::isfinite(phi)) {
        index[p] = static_cast<int>(phi_.size());
        phi_.push_back(phi);
      }
    }
    std::vector<WarpCache::Pixel> pixels(phi_.size());
    for (int p = 0; p < kRows * kCols; ++p) {
      if (index[p] >= 0) {
        pixels[index[p]] = {p / kCols, p % kCols, &phi_[index[p]]};
      }
    }
    for (const ElevationSource& s : data.sources) {
      warps_.emplace_back(sonar, s.source_from_target);
      images_.push_back(&s.image);
    }
    cache_ = std::make_unique<WarpCache>(&warps_, &images_, pixels,
                                         defaults.num_threads);
    ceres::Problem::Options options;
    options.evaluation_callback = cache_.get();
    options.disable_all_safety_checks = true;
    options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(options);
    auto add = [&](ceres::CostFunction* cost, std::vector<double*> params) {
      problem.AddResidualBlock(cost, nullptr, params);
      blocks_.push_back({std::unique_ptr<ceres::CostFunction>(cost), params});
      max_residuals_ = std::max(max_residuals_, cost->num_residuals());
    };
    std::vector<std::array<int, 9>> windows;
    for (int i = 0; i < kRows; ++i) {
      for (int j = 0; j < kCols; ++j) {
        const int v = index[size_t(i) * kCols + j];
        if (v < 0) continue;
        std::vector<int> seen;
        for (int s = 0; s < int(warps_.size()); ++s) {
          if (warps_[s].Warp(i, j, phi_[v]).inside) seen.push_back(s);
        }
        if (!seen.empty()) {
          const double k = double(seen.size());
          PixelDataCost::Weights weights;
          weights.photometric = defaults.lambda_r * (1 - defaults.beta) / k;
          weights.photometric_scale = defaults.photometric_l1_scale;
          std::array<int, 9> window;
          std::array<double, 9> target{};
          bool complete = i > 0 && j > 0 && i < kRows - 1 && j < kCols - 1;
          for (int m = 0; m < 9 && complete; ++m) {
            const int ii = i + m / 3 - 1, jj = j + m % 3 - 1;
            window[m] = index[size_t(ii) * kCols + jj];
            target[m] = data.target(ii, jj);
            complete = window[m] >= 0;
          }
          int window_index = -1;
          if (complete) {
            window_index = static_cast<int>(windows.size());
            windows.push_back(window);
            weights.ssim = defaults.lambda_r * defaults.beta / k;
          }
          add(new PixelDataCost(cache_.get(), v, seen, data.target(i, j),
                                window_index, target, weights),
              {&phi_[v]});
        }
        // Eq. 16 towards the next pixel in range and azimuth.
        std::array<double, 2> edge;
        std::vector<double*> params = {&phi_[v]};
        for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {0, 1}}) {
          if (i + di >= kRows || j + dj >= kCols) continue;
          const int u = index[size_t(i + di) * kCols + j + dj];
          if (u < 0) continue;
          edge[params.size() - 1] =
              SmoothnessCost::EdgeWeight(data.target(i, j),
                                         data.target(i + di, j + dj)) /
              aperture;
          params.push_back(&phi_[u]);
        }
        if (params.size() == 2) {
          add(SmoothnessStencilCost<1>::Create({edge[0]}, defaults.lambda_s,
                                               defaults.smoothness_l1_scale),
              params);
        } else if (params.size() == 3) {
          add(SmoothnessStencilCost<2>::Create(edge, defaults.lambda_s,
                                               defaults.smoothness_l1_scale),
              params);
        }
      }
    }
    cache_->EnableWindows(windows);
    double ceres_cost = 0.0;
    CHECK(problem.Evaluate(ceres::Problem::EvaluateOptions(), &ceres_cost,
                           nullptr, nullptr, nullptr));
    const double cost = Evaluate(false);
    CHECK_NEAR(cost, ceres_cost, 1e-9 * ceres_cost);
  }

  // The total cost ½ Σ |f|² at the current elevations (the losses are
  // folded into the residuals, robust_l1.h); with `jacobians` every functor
  // also writes df/dφ of each of its parameters.
  double Evaluate(bool jacobians) {
    cache_->Update();
    std::vector<double> residuals(max_residuals_);
    std::vector<double> jacobian(3 * max_residuals_);
    double* jacobian_ptrs[3] = {&jacobian[0], &jacobian[max_residuals_],
                                &jacobian[2 * max_residuals_]};
    double cost = 0.0;
    for (const Block& b : blocks_) {
      CHECK(b.cost->Evaluate(b.parameters.data(), residuals.data(),
                             jacobians ? jacobian_ptrs : nullptr));
      for (int r = 0; r < b.cost->num_residuals(); ++r) {
        cost += 0.5 * residuals[r] * residuals[r];
      }
    }
    return cost;
  }
  int num_parameters() const { return static_cast<int>(phi_.size()); }
  int num_residual_blocks() const { return static_cast<int>(blocks_.size()); }

 private:
  struct Block {
    std::unique_ptr<ceres::CostFunction> cost;
    std::vector<double*> parameters;  // 1 to 3 blocks of size 1
  };
  std::vector<double> phi_;
  std::vector<InverseWarp> warps_;
  std::vector<const Image*> images_;
  std::unique_ptr<WarpCache> cache_;
  std::vector<Block> blocks_;
  int max_residuals_ = 1;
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
