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
// truth, the cached photometric term and the constant-elevation SSIM window
// per source that sees it, and Eq. 16 towards the next pixel in range and
// azimuth, with the solver's default weights and losses. One evaluation =
// refresh the warp cache (its threads, as in a solve), then every block's
// cost functor and robust loss, on one thread; the Jacobian variant also
// asks every functor for its Jacobian. This times the functors themselves:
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

// The residual blocks of one frame at the ground-truth elevations.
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
      if (index[p] >= 0)
        pixels[index[p]] = {p / kCols, p % kCols, &phi_[index[p]]};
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
    options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(options);
    auto add = [&](ceres::CostFunction* cost, ceres::LossFunction* loss,
                   double* a, double* b) {
      blocks_.push_back(
          {std::unique_ptr<ceres::CostFunction>(cost), loss, {a, b}});
      if (b == nullptr) {
        problem.AddResidualBlock(cost, loss, a);
      } else {
        problem.AddResidualBlock(cost, loss, a, b);
      }
    };
    const double w = defaults.lambda_r;
    // The photometric weight averages over the k sources that see a pixel.
    std::vector<ceres::LossFunction*> photometric(warps_.size() + 1);
    for (size_t k = 1; k < photometric.size(); ++k) {
      losses_.emplace_back(new ceres::ScaledLoss(
          new ceres::SoftLOneLoss(defaults.photometric_l1_scale),
          w * (1 - defaults.beta) / k / defaults.photometric_l1_scale,
          ceres::TAKE_OWNERSHIP));
      photometric[k] = losses_.back().get();
    }
    losses_.emplace_back(new ceres::ScaledLoss(
        new ceres::SoftLOneLoss(defaults.smoothness_l1_scale),
        defaults.lambda_s / defaults.smoothness_l1_scale,
        ceres::TAKE_OWNERSHIP));
    ceres::LossFunction* smoothness = losses_.back().get();
    std::vector<std::array<int, 9>> windows;
    for (int i = 0; i < kRows; ++i) {
      for (int j = 0; j < kCols; ++j) {
        const int v = index[size_t(i) * kCols + j];
        if (v < 0) continue;
        std::vector<int> seen;
        for (int s = 0; s < int(warps_.size()); ++s) {
          if (warps_[s].Warp(i, j, phi_[v]).inside) seen.push_back(s);
        }
        for (int s : seen) {
          add(new CachedPhotometricCost(cache_.get(), cache_->Slot(v, s),
                                        data.target(i, j)),
              photometric[seen.size()], &phi_[v], nullptr);
        }
        std::array<int, 9> window;
        std::array<double, 9> target;
        bool complete = i > 0 && j > 0 && i < kRows - 1 && j < kCols - 1;
        for (int m = 0; m < 9 && complete; ++m) {
          const int ii = i + m / 3 - 1, jj = j + m % 3 - 1;
          window[m] = index[size_t(ii) * kCols + jj];
          target[m] = data.target(ii, jj);
          complete = window[m] >= 0;
        }
        if (complete && !seen.empty()) {
          for (int s : seen) {
            add(new CachedWindowSsimCost(
                    cache_.get(), cache_->WindowSlot(int(windows.size()), s, 0),
                    target, w * defaults.beta / seen.size()),
                nullptr, &phi_[v], nullptr);
          }
          windows.push_back(window);
        }
        for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {0, 1}}) {
          if (i + di >= kRows || j + dj >= kCols) continue;
          const int u = index[size_t(i + di) * kCols + j + dj];
          if (u < 0) continue;
          add(SmoothnessCost::Create(
                  SmoothnessCost::EdgeWeight(data.target(i, j),
                                             data.target(i + di, j + dj)) /
                  aperture),
              smoothness, &phi_[v], &phi_[u]);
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

  // The total cost Σ ½ ρ(r²) at the current elevations; with `jacobians`
  // every functor also writes dr/dφ of each of its parameters.
  double Evaluate(bool jacobians) {
    cache_->Update();
    double cost = 0.0;
    for (const Block& b : blocks_) {
      double residual = 0.0, jacobian[2];
      double* jacobian_ptrs[2] = {&jacobian[0], &jacobian[1]};
      CHECK(b.cost->Evaluate(b.parameters.data(), &residual,
                             jacobians ? jacobian_ptrs : nullptr));
      double rho[3] = {residual * residual, 1.0, 0.0};
      if (b.loss != nullptr) b.loss->Evaluate(residual * residual, rho);
      cost += 0.5 * rho[0];
    }
    return cost;
  }
  int num_parameters() const { return static_cast<int>(phi_.size()); }
  int num_residual_blocks() const { return static_cast<int>(blocks_.size()); }

 private:
  std::vector<double> phi_;
  std::vector<InverseWarp> warps_;
  std::vector<const Image*> images_;
  std::unique_ptr<WarpCache> cache_;
  struct Block {
    std::unique_ptr<ceres::CostFunction> cost;
    ceres::LossFunction* loss;  // in losses_, or null
    std::array<double*, 2> parameters;
  };
  std::vector<std::unique_ptr<ceres::LossFunction>> losses_;
  std::vector<Block> blocks_;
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
