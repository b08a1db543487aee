#include "solver/elevation_solver.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "solver/elevation_pyramid.h"
#include "solver/inverse_warp.h"
#include "solver/photometric_cost.h"
#include "solver/pixel_data_cost.h"
#include "solver/smoothness_cost.h"
#include "solver/ssim_cost.h"
#include "solver/warp_cache.h"

namespace fls3d {
namespace {

double Now() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// Cost of a set of residual blocks at the current parameters, block by
// block (Problem::Evaluate over a subset builds a whole evaluator first,
// which costs more than the evaluation). The warp cache must be up to date.
double EvaluateCost(const ceres::Problem& problem,
                    const std::vector<ceres::ResidualBlockId>& blocks) {
  double total = 0.0;
  for (ceres::ResidualBlockId block : blocks) {
    double cost = 0.0, residual;
    problem.EvaluateResidualBlockAssumingParametersUnchanged(
        block, /*apply_loss_function=*/true, &cost, &residual, nullptr);
    total += cost;
  }
  return total;
}

// Gain per source and band of target rows, a = Σ I_t / Σ Ĩ_s over the band's
// solved pixels at the current elevations, bias 0. The sonar's brightness
// change between views is multiplicative (ensonified area, incidence), and a
// ratio of sums is not biased by misalignment, unlike a least-squares slope
// (regression dilution: it shrinks the gain when Ĩ is misregistered).
// Refreshes the cache at the current elevations first.
void FitCompensation(int bands, int rows, const ElevationProblemData& data,
                     WarpCache* cache) {
  cache->Update();
  const int num_sources = static_cast<int>(data.sources.size());
  std::vector<double> sx(bands * num_sources, 0.0), sy(sx), n(sx);
  for (int v = 0; v < cache->num_pixels(); ++v) {
    const WarpCache::Pixel& pixel = cache->pixel(v);
    const int band = std::min(bands - 1, pixel.row * bands / rows);
    const double y = data.target(pixel.row, pixel.col);
    for (int s = 0; s < num_sources; ++s) {
      const int k = band * num_sources + s;
      sx[k] += cache->raw_intensity(cache->Slot(v, s));
      sy[k] += y;
      n[k] += 1.0;
    }
  }
  std::vector<double> gain(bands * num_sources, 1.0), bias(gain.size(), 0.0);
  for (size_t k = 0; k < gain.size(); ++k) {
    // Bands with few pixels or no signal keep the identity.
    if (n[k] >= 20 && sx[k] > 1e-6 * n[k]) gain[k] = sy[k] / sx[k];
  }
  cache->SetCompensation(bands, rows, gain, bias);
}

}  // namespace

bool ElevationSolverOptions::Check(std::string* error) const {
  std::ostringstream s;
  if (!(beta >= 0.0 && beta <= 1.0)) {
    s << "beta = " << beta << " must be in [0, 1]";
  } else if (!(lambda_r >= 0.0) || !std::isfinite(lambda_r)) {
    s << "lambda_r = " << lambda_r << " must be >= 0";
  } else if (!(lambda_s >= 0.0) || !std::isfinite(lambda_s)) {
    s << "lambda_s = " << lambda_s << " must be >= 0";
  } else if (!(photometric_l1_scale > 0.0) ||
             !std::isfinite(photometric_l1_scale)) {
    s << "photometric_l1_scale = " << photometric_l1_scale << " must be > 0";
  } else if (!(smoothness_l1_scale > 0.0) ||
             !std::isfinite(smoothness_l1_scale)) {
    s << "smoothness_l1_scale = " << smoothness_l1_scale << " must be > 0";
  } else if (!std::isfinite(initial_elevation_rad)) {
    s << "initial_elevation_rad = " << initial_elevation_rad
      << " must be finite";
  } else if (linear_solver != "sparse_normal_cholesky" &&
             linear_solver != "eigen_sparse_normal_cholesky" &&
             linear_solver != "cgnr") {
    s << "linear_solver = '" << linear_solver
      << "' must be 'sparse_normal_cholesky', "
         "'eigen_sparse_normal_cholesky' or 'cgnr'";
  } else if (max_iterations < 0) {
    s << "max_iterations = " << max_iterations << " must be >= 0";
  } else if (!(function_tolerance > 0.0)) {
    s << "function_tolerance = " << function_tolerance << " must be > 0";
  } else if (photometric_compensation && !use_warp_cache) {
    s << "photometric_compensation needs use_warp_cache";
  } else if (compensation_bands < 1) {
    s << "compensation_bands = " << compensation_bands << " must be >= 1";
  } else if (pyramid_levels < 1) {
    s << "pyramid_levels = " << pyramid_levels << " must be >= 1";
  } else if (num_threads < 1) {
    s << "num_threads = " << num_threads << " must be >= 1";
  } else {
    std::string sweep_error;
    if (!sweep.Check(&sweep_error)) s << "sweep." << sweep_error;
  }
  if (error != nullptr) *error = s.str();
  return s.str().empty();
}

std::string SolveSummary::BriefReport() const {
  std::ostringstream s;
  s << "termination " << termination << ", cost " << initial_cost << " -> "
    << final_cost << " (photometric " << photometric_cost << ", ssim "
    << ssim_cost << ", smoothness " << smoothness_cost << "), " << iterations
    << " iterations, " << total_seconds << " s";
  return s.str();
}

bool SolveElevation(const ElevationSolverOptions& options,
                    const ElevationProblemData& data,
                    ElevationSolution* solution, SolveSummary* summary,
                    std::string* error) {
  const double start = Now();
  *summary = SolveSummary();
  std::string why;
  if (!options.Check(&why)) {
    *error = "solver options: " + why;
    return false;
  }
  if (!data.Check(&why)) {
    *error = "problem data: " + why;
    return false;
  }
  if (options.use_refinement &&
      options.linear_solver == "sparse_normal_cholesky" &&
      !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    *error =
        "linear_solver 'sparse_normal_cholesky' needs Ceres built with "
        "SuiteSparse, which this Ceres lacks; use linear_solver 'cgnr'";
    return false;
  }
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const size_t n = static_cast<size_t>(rows) * cols;
  const double bound = sonar.max_elevation_rad();
  const double aperture = 2.0 * bound;

  // Stage 0: the coarser levels of the pyramid, whose solution starts this
  // one.
  Image coarse_start;
  CoarseProblem coarse;
  if (options.pyramid_levels > 1 && HalveProblem(data, &coarse)) {
    ElevationSolverOptions coarse_options = options;
    coarse_options.pyramid_levels = options.pyramid_levels - 1;
    ElevationSolution coarse_solution;
    SolveSummary coarse_summary;
    std::string coarse_error;
    if (SolveElevation(coarse_options, coarse.data, &coarse_solution,
                       &coarse_summary, &coarse_error)) {
      coarse_start =
          UpsampleElevation(coarse_solution.elevation_rad, rows, cols);
    }
    summary->pyramid_seconds = Now() - start;
  }

  // Stage 1: initial elevations, and which pixels any source sees.
  const double sweep_start = Now();
  ElevationSweepResult sweep;
  ElevationSweepOptions sweep_options = options.sweep;
  sweep_options.num_threads = options.num_threads;
  if (coarse_start.empty()) {
    SweepElevation(sweep_options, data, &sweep);
  } else {
    FindSeenPixels(sweep_options, data, &sweep.seen);
  }
  summary->sweep_seconds = Now() - sweep_start;

  // Stage 2: the Ceres problem over the seen mask pixels.
  const double setup_start = Now();
  std::vector<int> index(n, -1);
  std::vector<double> phi;
  int num_mask = 0, num_unseen = 0;
  for (size_t p = 0; p < n; ++p) {
    if (!data.mask[p]) continue;
    ++num_mask;
    if (!sweep.seen[p]) {
      ++num_unseen;
      continue;
    }
    index[p] = static_cast<int>(phi.size());
    // The coarse solution where it exists, else the sweep (when on), else
    // the constant start.
    double start_phi = options.initial_elevation_rad;
    if (!coarse_start.empty()) {
      if (std::isfinite(coarse_start.data()[p]))
        start_phi = coarse_start.data()[p];
    } else if (options.use_sweep) {
      start_phi = sweep.elevation_rad.data()[p];
    }
    phi.push_back(std::min(std::max(start_phi, -bound), bound));
  }
  solution->num_mask_pixels = num_mask;
  solution->num_unseen_pixels = num_unseen;
  solution->num_solved_pixels = static_cast<int>(phi.size());
  if (phi.empty()) {
    *error =
        "no mask pixel is seen by any source at any elevation: the "
        "sources do not overlap the target view";
    return false;
  }

  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  const int num_sources = static_cast<int>(data.sources.size());
  std::vector<const Image*> source_images;
  for (const ElevationSource& s : data.sources)
    source_images.push_back(&s.image);
  std::vector<WarpCache::Pixel> cache_pixels(phi.size());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const int v = index[static_cast<size_t>(i) * cols + j];
      if (v >= 0) cache_pixels[v] = {i, j, &phi[v]};
    }
  }
  WarpCache cache(&warps, &source_images, std::move(cache_pixels),
                  options.num_threads);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // Every block is built here from checked data; Ceres's per-block checks
  // (duplicate and overlapping blocks) cost setup time for nothing.
  problem_options.disable_all_safety_checks = true;
  if (options.use_warp_cache) problem_options.evaluation_callback = &cache;
  if (options.context != nullptr) problem_options.context = options.context;
  ceres::Problem problem(problem_options);
  for (double& v : phi) {
    problem.AddParameterBlock(&v, 1);
    problem.SetParameterLowerBound(&v, 0, -bound);
    problem.SetParameterUpperBound(&v, 0, bound);
  }
  // Losses approximating L1, one per weight (ScaledLoss by w / scale makes
  // the cost w |r| above the scale). Photometric weights depend on how many
  // sources see the pixel (the average over sources of Eq. 15).
  std::vector<std::unique_ptr<ceres::LossFunction>> losses;
  auto l1_loss = [&](double weight, double scale) {
    losses.emplace_back(new ceres::ScaledLoss(
        new ceres::SoftLOneLoss(scale), weight / scale, ceres::TAKE_OWNERSHIP));
    return losses.back().get();
  };
  std::vector<ceres::LossFunction*> photometric_loss(num_sources + 1, nullptr);
  for (int k = 1; k <= num_sources; ++k) {
    photometric_loss[k] = l1_loss(options.lambda_r * (1.0 - options.beta) / k,
                                  options.photometric_l1_scale);
  }
  ceres::LossFunction* smoothness_loss =
      l1_loss(options.lambda_s, options.smoothness_l1_scale);

  std::vector<ceres::ResidualBlockId> photometric_blocks, ssim_blocks,
      smoothness_blocks;
  // Which sources see each pixel at its initial elevation.
  std::vector<std::vector<int>> seen_by(phi.size());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const int v = index[static_cast<size_t>(i) * cols + j];
      if (v < 0) continue;
      for (int s = 0; s < num_sources; ++s) {
        if (warps[s].Warp(i, j, phi[v]).inside) seen_by[v].push_back(s);
      }
    }
  }
  const bool ssim = options.use_ssim && options.beta > 0.0;
  const bool constant_window =
      options.use_warp_cache && options.ssim_constant_elevation_window;
  // Constant-elevation SSIM windows: their nine pixels.
  std::vector<std::array<int, 9>> windows;
  // The SSIM window centred at (i, j) when all nine pixels are solved: its
  // pixels' parameter indices and target intensities.
  auto complete_window = [&](int i, int j, std::array<int, 9>* pixel_of,
                             std::array<double, 9>* target) {
    if (i <= 0 || j <= 0 || i >= rows - 1 || j >= cols - 1) return false;
    for (int m = 0; m < 9; ++m) {
      const int r = i + m / 3 - 1, c = j + m % 3 - 1;
      (*pixel_of)[m] = index[static_cast<size_t>(r) * cols + c];
      if ((*pixel_of)[m] < 0) return false;
      (*target)[m] = data.target(r, c);
    }
    return true;
  };
  // One data block and one smoothness block per pixel (pixel_data_cost.h,
  // SmoothnessStencilCost), the L1 folded into the residuals: the fast
  // path. The per-term blocks below (one per term, source and neighbour,
  // with Ceres loss functions) remain for the plain autodiff functors and
  // the 9-parameter SSIM windows; both minimize the same cost.
  const bool per_pixel_blocks =
      options.use_warp_cache && (!ssim || constant_window);
  std::vector<const PixelDataCost*> data_costs;
  if (per_pixel_blocks) {
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const int v = index[static_cast<size_t>(i) * cols + j];
        if (v < 0) continue;
        const int k = static_cast<int>(seen_by[v].size());
        if (k > 0) {
          PixelDataCost::Weights weights;
          weights.photometric = options.lambda_r * (1.0 - options.beta) / k;
          weights.photometric_scale = options.photometric_l1_scale;
          std::array<int, 9> pixel_of;
          std::array<double, 9> target{};
          int window = -1;
          if (ssim && complete_window(i, j, &pixel_of, &target)) {
            window = static_cast<int>(windows.size());
            windows.push_back(pixel_of);
            weights.ssim = options.lambda_r * options.beta / k;
          }
          auto* cost =
              new PixelDataCost(&cache, v, seen_by[v], data.target(i, j),
                                window, target, weights);
          data_costs.push_back(cost);
          problem.AddResidualBlock(cost, nullptr, &phi[v]);
        }
        if (options.lambda_s <= 0.0) continue;
        // Eq. 16 towards the next pixel in range (row) and azimuth (column).
        std::array<double, 2> edge;
        std::array<double*, 2> next;
        int num_next = 0;
        for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {0, 1}}) {
          const int ii = i + di, jj = j + dj;
          if (ii >= rows || jj >= cols) continue;
          const int u = index[static_cast<size_t>(ii) * cols + jj];
          if (u < 0) continue;
          edge[num_next] = SmoothnessCost::EdgeWeight(data.target(i, j),
                                                      data.target(ii, jj)) /
                           aperture;
          next[num_next++] = &phi[u];
        }
        if (num_next == 1) {
          smoothness_blocks.push_back(problem.AddResidualBlock(
              SmoothnessStencilCost<1>::Create({edge[0]}, options.lambda_s,
                                               options.smoothness_l1_scale),
              nullptr, &phi[v], next[0]));
        } else if (num_next == 2) {
          smoothness_blocks.push_back(problem.AddResidualBlock(
              SmoothnessStencilCost<2>::Create(edge, options.lambda_s,
                                               options.smoothness_l1_scale),
              nullptr, &phi[v], next[0], next[1]));
        }
      }
    }
  }
  for (int i = 0; i < rows && !per_pixel_blocks; ++i) {
    for (int j = 0; j < cols; ++j) {
      const int v = index[static_cast<size_t>(i) * cols + j];
      if (v < 0) continue;
      const int k = static_cast<int>(seen_by[v].size());
      if (options.beta < 1.0) {
        for (int s : seen_by[v]) {
          ceres::CostFunction* cost =
              options.use_warp_cache
                  ? static_cast<ceres::CostFunction*>(new CachedPhotometricCost(
                        &cache, cache.Slot(v, s), data.target(i, j)))
                  : PhotometricCost::Create(&warps[s], &data.sources[s].image,
                                            i, j, data.target(i, j));
          photometric_blocks.push_back(
              problem.AddResidualBlock(cost, photometric_loss[k], &phi[v]));
        }
      }
      // SSIM on the 3x3 window centred here, when all nine are solved.
      std::array<int, 9> pixel_of;
      std::array<double, 9> target;
      if (ssim && k > 0 && complete_window(i, j, &pixel_of, &target)) {
        const double weight = options.lambda_r * options.beta / k;
        std::array<int, 9> wr, wc;
        std::array<double*, 9> params;
        for (int m = 0; m < 9; ++m) {
          wr[m] = i + m / 3 - 1;
          wc[m] = j + m % 3 - 1;
          params[m] = &phi[pixel_of[m]];
        }
        for (int s : seen_by[v]) {
          std::array<int, 9> slots;
          for (int m = 0; m < 9; ++m) slots[m] = cache.Slot(pixel_of[m], s);
          ceres::CostFunction* cost =
              options.use_warp_cache
                  ? static_cast<ceres::CostFunction*>(
                        new CachedSsimCost(&cache, slots, target, weight))
                  : SsimCost::Create(&warps[s], &data.sources[s].image, wr, wc,
                                     target, weight);
          ssim_blocks.push_back(problem.AddResidualBlock(
              cost, nullptr, params[0], params[1], params[2], params[3],
              params[4], params[5], params[6], params[7], params[8]));
        }
      }
      // Eq. 16 towards the next pixel in range (row) and azimuth (column).
      if (options.lambda_s > 0.0) {
        for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {0, 1}}) {
          const int ii = i + di, jj = j + dj;
          if (ii >= rows || jj >= cols) continue;
          const int u = index[static_cast<size_t>(ii) * cols + jj];
          if (u < 0) continue;
          smoothness_blocks.push_back(problem.AddResidualBlock(
              SmoothnessCost::Create(
                  SmoothnessCost::EdgeWeight(data.target(i, j),
                                             data.target(ii, jj)) /
                  aperture),
              smoothness_loss, &phi[v], &phi[u]));
        }
      }
    }
  }
  if (!windows.empty()) cache.EnableWindows(windows);
  if (options.photometric_compensation) {
    FitCompensation(options.compensation_bands, rows, data, &cache);
  }
  summary->num_parameters = static_cast<int>(phi.size());
  summary->num_residual_blocks = problem.NumResidualBlocks();
  summary->setup_seconds = Now() - setup_start;

  // Per-term costs at the current elevations.
  auto term_costs = [&](double* photometric, double* ssim_cost,
                        double* smoothness) {
    cache.Update();
    *photometric = EvaluateCost(problem, photometric_blocks);
    // Remove the constant ε²/2 each SSIM block adds (ssim_cost.h).
    *ssim_cost = EvaluateCost(problem, ssim_blocks) - 0.5 * SsimCost::kEpsilon *
                                                          SsimCost::kEpsilon *
                                                          ssim_blocks.size();
    for (const PixelDataCost* cost : data_costs) {
      double p, s;
      cost->TermCosts(&p, &s);
      *photometric += p;
      *ssim_cost += s;
    }
    *smoothness = EvaluateCost(problem, smoothness_blocks);
  };
  summary->termination = "NO_REFINEMENT";
  summary->usable = true;
  const bool refine = options.use_refinement && problem.NumResidualBlocks() > 0;
  if (!refine) {
    // The total as Ceres counts it, with SSIM's constants.
    cache.Update();
    double total = 0.0;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &total, nullptr,
                     nullptr, nullptr);
    summary->initial_cost = summary->final_cost = total;
  }
  if (refine) {
    ceres::Solver::Options solver_options;
    solver_options.minimizer_type = ceres::TRUST_REGION;
    solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    if (options.linear_solver == "eigen_sparse_normal_cholesky") {
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver_options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    } else if (options.linear_solver == "cgnr") {
      solver_options.linear_solver_type = ceres::CGNR;
      solver_options.preconditioner_type = ceres::JACOBI;
    } else {
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    }
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.function_tolerance = options.function_tolerance;
    solver_options.num_threads = options.num_threads;
    solver_options.minimizer_progress_to_stdout = options.verbose;
    solver_options.logging_type =
        options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
    const double refine_start = Now();
    // With compensation, a second round refits the gains at the first
    // round's elevations (the sweep's are biased by the very brightness
    // change being compensated) and refines again.
    const int rounds = options.photometric_compensation ? 2 : 1;
    for (int round = 0; round < rounds; ++round) {
      if (round > 0) {
        FitCompensation(options.compensation_bands, rows, data, &cache);
      }
      ceres::Solver::Summary ceres_summary;
      ceres::Solve(solver_options, &problem, &ceres_summary);
      summary->termination =
          ceres::TerminationTypeToString(ceres_summary.termination_type);
      summary->message = ceres_summary.message;
      if (round == 0) summary->initial_cost = ceres_summary.initial_cost;
      summary->final_cost = ceres_summary.final_cost;
      summary->iterations += static_cast<int>(ceres_summary.iterations.size());
      summary->jacobian_seconds +=
          ceres_summary.jacobian_evaluation_time_in_seconds +
          ceres_summary.residual_evaluation_time_in_seconds;
      summary->linear_solver_seconds +=
          ceres_summary.linear_solver_time_in_seconds;
      summary->usable = ceres_summary.IsSolutionUsable();
    }
    summary->refine_seconds = Now() - refine_start;
  }
  term_costs(&summary->photometric_cost, &summary->ssim_cost,
             &summary->smoothness_cost);

  solution->elevation_rad =
      Image(rows, cols, std::numeric_limits<float>::quiet_NaN());
  solution->solved.assign(n, 0);
  for (size_t p = 0; p < n; ++p) {
    if (index[p] < 0) continue;
    const double v = phi[index[p]];
    if (!std::isfinite(v)) {
      summary->usable = false;
      continue;
    }
    solution->elevation_rad.data()[p] =
        static_cast<float>(std::min(std::max(v, -bound), bound));
    solution->solved[p] = 1;
  }
  summary->total_seconds = Now() - start;
  return true;
}

}  // namespace fls3d
