#include "solver/elevation_objective.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <utility>

#include "solver/photometric_cost.h"
#include "solver/smoothness_cost.h"
#include "solver/ssim_cost.h"

namespace fls3d {
namespace {

// Cost of a set of residual blocks at the current parameters, block by
// block (Problem::Evaluate over a subset builds a whole evaluator first,
// which costs more than the evaluation). The warp cache must be up to date.
double EvaluateCost(const ceres::Problem& problem,
                    const std::vector<ceres::ResidualBlockId>& blocks) {
  double total = 0.0;
  std::vector<double> residuals;
  for (ceres::ResidualBlockId block : blocks) {
    residuals.resize(
        problem.GetCostFunctionForResidualBlock(block)->num_residuals());
    double cost = 0.0;
    problem.EvaluateResidualBlockAssumingParametersUnchanged(
        block, /*apply_loss_function=*/true, &cost, residuals.data(), nullptr);
    total += cost;
  }
  return total;
}

}  // namespace

ElevationObjective::ElevationObjective(const ElevationSolverOptions& options,
                                       const ElevationProblemData& data,
                                       UnknownIndex index,
                                       std::vector<double> start_rad,
                                       const std::vector<Rigid3d>& motion_start,
                                       Holding holding)
    : options_(options),
      data_(data),
      index_(std::move(index)),
      phi_(std::move(start_rad)) {
  CHECK_EQ(index_.num_unknowns(), static_cast<int>(phi_.size()));
  MakeWarpCache(motion_start);
  MakeProblem(holding);
  if (options.refine_motion) AddMotionBlocks(motion_start);
  FindSeenSources();
  if (UsesPerPixelBlocks()) {
    AddPerPixelBlocks();
  } else {
    AddPerTermBlocks();
  }
  Finish();
}

// One warp per source (at motion_start with refine_motion, when given) and
// the cache over every unknown.
void ElevationObjective::MakeWarpCache(
    const std::vector<Rigid3d>& motion_start) {
  const bool start = options_.refine_motion && !motion_start.empty();
  for (size_t s = 0; s < data_.sources.size(); ++s) {
    warps_.emplace_back(
        *data_.sonar,
        start ? motion_start[s] : data_.sources[s].source_from_target);
    source_images_.push_back(&data_.sources[s].image);
  }
  std::vector<WarpCache::Pixel> cache_pixels(phi_.size());
  for (int v = 0; v < index_.num_unknowns(); ++v) {
    cache_pixels[v] = {index_.row(v), index_.col(v), &phi_[v]};
  }
  cache_ = std::make_unique<WarpCache>(
      &warps_, &source_images_, std::move(cache_pixels), options_.num_threads);
}

ceres::Problem& ElevationObjective::problem() {
  CHECK(problem_ != nullptr) << "an objective of terms only has no problem";
  return *problem_;
}

// The problem and its bounded elevation blocks (none with kTermsOnly).
void ElevationObjective::MakeProblem(Holding holding) {
  if (holding == Holding::kTermsOnly) return;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // Every block is built here from checked data; Ceres's per-block checks
  // (duplicate and overlapping blocks) cost setup time for nothing.
  problem_options.disable_all_safety_checks = true;
  if (options_.use_warp_cache) {
    problem_options.evaluation_callback = cache_.get();
  }
  if (options_.context != nullptr) problem_options.context = options_.context;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  const double bound = data_.sonar->max_elevation_rad();
  for (double& v : phi_) {
    problem_->AddParameterBlock(&v, 1);
    problem_->SetParameterLowerBound(&v, 0, -bound);
    problem_->SetParameterUpperBound(&v, 0, bound);
  }
}

void ElevationObjective::AddBlock(std::unique_ptr<ceres::CostFunction> cost,
                                  ceres::LossFunction* loss,
                                  double* const* parameters, int num_parameters,
                                  std::vector<ceres::ResidualBlockId>* blocks,
                                  std::vector<TermRecord>* terms) {
  costs_.push_back(std::move(cost));
  ceres::CostFunction* added = costs_.back().get();
  if (problem_ != nullptr) {
    blocks->push_back(
        problem_->AddResidualBlock(added, loss, parameters, num_parameters));
    return;
  }
  if (terms == nullptr) return;
  terms->push_back(
      {added, loss, static_cast<int>(term_parameters_.size()), num_parameters});
  term_parameters_.insert(term_parameters_.end(), parameters,
                          parameters + num_parameters);
}

// Which sources see each unknown at its start elevation.
void ElevationObjective::FindSeenSources() {
  seen_by_.assign(phi_.size(), {});
  for (int v = 0; v < index_.num_unknowns(); ++v) {
    for (size_t s = 0; s < warps_.size(); ++s) {
      if (warps_[s].Sees(index_.row(v), index_.col(v), phi_[v])) {
        seen_by_[v].push_back(static_cast<int>(s));
      }
    }
  }
}

bool ElevationObjective::SsimOn() const {
  return options_.use_ssim && options_.beta > 0.0;
}

bool ElevationObjective::UsesPerPixelBlocks() const {
  return options_.use_warp_cache &&
         (!SsimOn() || options_.ssim_constant_elevation_window);
}

bool ElevationObjective::CompleteWindow(int row, int col,
                                        Window* window) const {
  if (row <= 0 || col <= 0 || row >= index_.rows() - 1 ||
      col >= index_.cols() - 1) {
    return false;
  }
  for (int m = 0; m < 9; ++m) {
    const int r = row + m / 3 - 1, c = col + m % 3 - 1;
    window->unknown[m] = index_.at(r, c);
    if (window->unknown[m] < 0) return false;
    window->target[m] = data_.target(r, c);
  }
  return true;
}

ceres::LossFunction* ElevationObjective::NewL1Loss(double weight,
                                                   double scale) {
  losses_.emplace_back(new ceres::ScaledLoss(
      new ceres::SoftLOneLoss(scale), weight / scale, ceres::TAKE_OWNERSHIP));
  return losses_.back().get();
}

int ElevationObjective::NextUnknown(int v, int row_step, int col_step) const {
  const int row = index_.row(v) + row_step, col = index_.col(v) + col_step;
  if (row >= index_.rows() || col >= index_.cols()) {
    return UnknownIndex::kNotSolved;
  }
  return index_.at(row, col);
}

double ElevationObjective::EdgeWeight(int v, int u) const {
  const double aperture = 2.0 * data_.sonar->max_elevation_rad();
  return SmoothnessCost::EdgeWeight(
             data_.target(index_.row(v), index_.col(v)),
             data_.target(index_.row(u), index_.col(u))) /
         aperture;
}

void ElevationObjective::AddPerPixelBlocks() {
  for (int v = 0; v < index_.num_unknowns(); ++v) {
    if (!seen_by_[v].empty()) AddPixelDataBlock(v);
    if (options_.lambda_s > 0.0) AddSmoothnessEdges(v);
  }
}

// All data terms of unknown v in one block (the photometric average over
// the k sources that see it, Eq. 15).
void ElevationObjective::AddPixelDataBlock(int v) {
  const int row = index_.row(v), col = index_.col(v);
  const int k = static_cast<int>(seen_by_[v].size());
  PixelDataCost::Weights weights;
  weights.photometric = options_.lambda_r * (1.0 - options_.beta) / k;
  weights.photometric_scale = options_.photometric_l1_scale;
  weights.reweighted = Reweighted();
  weights.linearize_exact = &linearize_exact_;
  Window window_of{};
  int window = -1;
  if (SsimOn() && CompleteWindow(row, col, &window_of)) {
    window = static_cast<int>(windows_.size());
    windows_.push_back(window_of.unknown);
    weights.ssim = options_.lambda_r * options_.beta / k;
  }
  const double target = data_.target(row, col);
  ceres::CostFunction* cost;
  std::vector<double*> blocks;
  if (options_.refine_motion) {
    cost = NewMotionDataCost(v, seen_by_[v], target, window, window_of.target,
                             weights, &blocks);
  } else {
    auto* pixel_cost = new PixelDataCost(cache_.get(), v, seen_by_[v], target,
                                         window, window_of.target, weights);
    data_costs_.push_back(pixel_cost);
    cost = pixel_cost;
    blocks.push_back(&phi_[v]);
  }
  AddBlock(std::unique_ptr<ceres::CostFunction>(cost), nullptr, blocks.data(),
           static_cast<int>(blocks.size()), &data_blocks_, &data_terms_);
  // Rows [photometric_s, ssim_s] per source (pixel_data_cost.h).
  std::vector<uint8_t> observed(2 * warps_.size(), 0);
  for (int s : seen_by_[v]) {
    observed[2 * s] = weights.photometric > 0.0;
    observed[2 * s + 1] = window >= 0 && weights.ssim > 0.0;
  }
  if (weights.reweighted) observed.push_back(0);  // the constant row
  data_row_observed_.insert(data_row_observed_.end(), observed.begin(),
                            observed.end());
}

// Eq. 16 towards the next pixel in range (row) and azimuth (column), one
// block.
void ElevationObjective::AddSmoothnessEdges(int v) {
  for (const auto& [row_step, col_step] : {std::pair<int, int>{1, 0}, {0, 1}}) {
    const int u = NextUnknown(v, row_step, col_step);
    if (u < 0) continue;
    double* const pair[2] = {&phi_[v], &phi_[u]};
    AddBlock(
        std::unique_ptr<ceres::CostFunction>(SmoothnessEdgeCost::Create(
            EdgeWeight(v, u), options_.lambda_s, options_.smoothness_l1_scale,
            Reweighted(), &linearize_exact_)),
        nullptr, pair, 2, &smoothness_blocks_, &smoothness_terms_);
  }
}

void ElevationObjective::AddPerTermBlocks() {
  // Photometric weights depend on how many sources see the pixel (the
  // average over sources of Eq. 15): one loss per count.
  const int num_sources = static_cast<int>(warps_.size());
  std::vector<ceres::LossFunction*> photometric_loss(num_sources + 1, nullptr);
  for (int k = 1; k <= num_sources; ++k) {
    photometric_loss[k] =
        NewL1Loss(options_.lambda_r * (1.0 - options_.beta) / k,
                  options_.photometric_l1_scale);
  }
  ceres::LossFunction* smoothness_loss =
      NewL1Loss(options_.lambda_s, options_.smoothness_l1_scale);
  for (int v = 0; v < index_.num_unknowns(); ++v) {
    const int k = static_cast<int>(seen_by_[v].size());
    if (options_.beta < 1.0) AddPhotometricTerms(v, photometric_loss[k]);
    if (SsimOn() && k > 0) AddSsimTerms(v);
    if (options_.lambda_s > 0.0) AddSmoothnessTerms(v, smoothness_loss);
  }
}

void ElevationObjective::AddPhotometricTerms(int v, ceres::LossFunction* loss) {
  const int row = index_.row(v), col = index_.col(v);
  for (int s : seen_by_[v]) {
    ceres::CostFunction* cost =
        options_.use_warp_cache
            ? static_cast<ceres::CostFunction*>(new CachedPhotometricCost(
                  cache_.get(), cache_->Slot(v, s), data_.target(row, col)))
            : PhotometricCost::Create(&warps_[s], &data_.sources[s].image, row,
                                      col, data_.target(row, col));
    double* const one[1] = {&phi_[v]};
    AddBlock(std::unique_ptr<ceres::CostFunction>(cost), loss, one, 1,
             &photometric_blocks_, &photometric_terms_);
  }
}

// SSIM on the 3x3 window centred at unknown v, when all nine are solved,
// each pixel warped with its own elevation.
void ElevationObjective::AddSsimTerms(int v) {
  const int row = index_.row(v), col = index_.col(v);
  Window window;
  if (!CompleteWindow(row, col, &window)) return;
  const double weight =
      options_.lambda_r * options_.beta / static_cast<int>(seen_by_[v].size());
  std::array<int, 9> rows, cols;
  std::array<double*, 9> params;
  for (int m = 0; m < 9; ++m) {
    rows[m] = row + m / 3 - 1;
    cols[m] = col + m % 3 - 1;
    params[m] = &phi_[window.unknown[m]];
  }
  for (int s : seen_by_[v]) {
    std::array<int, 9> slots;
    for (int m = 0; m < 9; ++m) slots[m] = cache_->Slot(window.unknown[m], s);
    ceres::CostFunction* cost =
        options_.use_warp_cache
            ? static_cast<ceres::CostFunction*>(new CachedSsimCost(
                  cache_.get(), slots, window.target, weight))
            : SsimCost::Create(&warps_[s], &data_.sources[s].image, rows, cols,
                               window.target, weight);
    AddBlock(std::unique_ptr<ceres::CostFunction>(cost), nullptr, params.data(),
             9, &ssim_blocks_, &ssim_terms_);
  }
}

// Eq. 16 towards the next pixel in range (row) and azimuth (column), one
// block per neighbour.
void ElevationObjective::AddSmoothnessTerms(int v, ceres::LossFunction* loss) {
  for (const auto& [row_step, col_step] : {std::pair<int, int>{1, 0}, {0, 1}}) {
    const int u = NextUnknown(v, row_step, col_step);
    if (u < 0) continue;
    double* const pair[2] = {&phi_[v], &phi_[u]};
    AddBlock(std::unique_ptr<ceres::CostFunction>(
                 SmoothnessCost::Create(EdgeWeight(v, u))),
             loss, pair, 2, &smoothness_blocks_, &smoothness_terms_);
  }
}

// The cache's windows, and the per-term data blocks after the per-pixel
// ones in data_blocks() (each of their rows an observation).
void ElevationObjective::Finish() {
  if (!windows_.empty()) cache_->EnableWindows(windows_);
  for (const auto* blocks : {&photometric_blocks_, &ssim_blocks_}) {
    for (ceres::ResidualBlockId block : *blocks) {
      data_blocks_.push_back(block);
      const int rows =
          problem_->GetCostFunctionForResidualBlock(block)->num_residuals();
      data_row_observed_.insert(data_row_observed_.end(), rows, 1);
    }
  }
  for (const auto* terms : {&photometric_terms_, &ssim_terms_}) {
    for (const TermRecord& term : *terms) {
      data_terms_.push_back(term);
      data_row_observed_.insert(data_row_observed_.end(),
                                term.cost->num_residuals(), 1);
    }
  }
}

// Gain per source and band of target rows, a = Σ I_t / Σ Ĩ_s over the band's
// solved pixels at the current elevations, bias 0. The sonar's brightness
// change between views is multiplicative (ensonified area, incidence), and a
// ratio of sums is not biased by misalignment, unlike a least-squares slope
// (regression dilution: it shrinks the gain when Ĩ is misregistered).
// Refreshes the cache at the current elevations first.
void ElevationObjective::FitCompensation() {
  WarpCache* cache = cache_.get();
  const int bands = options_.compensation_bands;
  const int rows = data_.sonar->rows();
  cache->Update();
  const int num_sources = static_cast<int>(data_.sources.size());
  std::vector<double> sx(bands * num_sources, 0.0), sy(sx), n(sx);
  for (int v = 0; v < cache->num_pixels(); ++v) {
    const WarpCache::Pixel& pixel = cache->pixel(v);
    const int band = std::min(bands - 1, pixel.row * bands / rows);
    const double y = data_.target(pixel.row, pixel.col);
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

void ElevationObjective::TermCosts(double* photometric, double* ssim,
                                   double* smoothness) {
  cache_->Update();
  *photometric = EvaluateCost(problem(), photometric_blocks_);
  // Remove the constant ε²/2 each SSIM block adds (ssim_cost.h).
  *ssim = EvaluateCost(problem(), ssim_blocks_) -
          0.5 * SsimCost::kEpsilon * SsimCost::kEpsilon * ssim_blocks_.size();
  for (const PixelDataCost* cost : data_costs_) {
    double p, s;
    cost->TermCosts(&p, &s);
    *photometric += p;
    *ssim += s;
  }
  for (const MotionDataCost* cost : motion_costs_) {
    double p, s;
    cost->TermCosts(&p, &s);
    *photometric += p;
    *ssim += s;
  }
  *smoothness = EvaluateCost(problem(), smoothness_blocks_);
}

}  // namespace fls3d
