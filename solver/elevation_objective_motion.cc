// ElevationObjective's motion refinement (elevation_solver.h,
// refine_motion): the motion blocks on SE(3), their navigation priors, and
// the data costs that depend on them.
#include <ceres/ceres.h>

#include <cmath>

#include "solver/elevation_objective.h"

namespace fls3d {

void ElevationObjective::AddMotionBlocks(
    const std::vector<Rigid3d>& motion_start) {
  motion_manifold_ = std::make_unique<SE3Manifold>();
  const int num_sources = static_cast<int>(data_.sources.size());
  motion_blocks_.resize(num_sources);
  std::vector<const double*> blocks;
  for (int s = 0; s < num_sources; ++s) {
    const ElevationSource& source = data_.sources[s];
    motion_blocks_[s] = BlockFromRigid(
        motion_start.empty() ? source.source_from_target : motion_start[s]);
    double* block = motion_blocks_[s].data();
    if (problem_ != nullptr) {
      problem_->AddParameterBlock(block, 7, motion_manifold_.get());
    }
    MotionVector sigma = source.motion_prior_sigma;
    if (sigma.isZero()) {
      sigma.head<3>().setConstant(options_.motion_prior_rotation_rad);
      sigma.tail<3>().setConstant(options_.motion_prior_translation_m);
    }
    motion_prior_sigma_.push_back(sigma);
    // The weight w scales the cost ½ |ξ/σ|²: residuals ξ / (σ / √w). The
    // wrapper's scale (1 until SetMotionPriorWeights) multiplies it further.
    auto* loss = new ceres::LossFunctionWrapper(
        new ceres::ScaledLoss(nullptr, 1.0, ceres::TAKE_OWNERSHIP),
        ceres::TAKE_OWNERSHIP);
    losses_.emplace_back(loss);
    motion_prior_losses_.push_back(loss);
    motion_prior_weights_.push_back(1.0);
    // No term: the diagnosis holds the motions fixed and reads no prior.
    AddBlock(std::unique_ptr<ceres::CostFunction>(MotionPriorCost::Create(
                 source.source_from_target,
                 sigma / std::sqrt(options_.motion_prior_weight))),
             loss, &block, 1, &motion_prior_blocks_, nullptr);
    blocks.push_back(block);
  }
  cache_->EnableMotion(std::move(blocks));
}

void ElevationObjective::SetMotionPriorWeights(
    const std::vector<double>& weight) {
  CHECK_EQ(weight.size(), motion_prior_losses_.size());
  for (size_t s = 0; s < weight.size(); ++s) {
    CHECK_GT(weight[s], 0.0);
    motion_prior_losses_[s]->Reset(
        new ceres::ScaledLoss(nullptr, weight[s], ceres::TAKE_OWNERSHIP),
        ceres::TAKE_OWNERSHIP);
    motion_prior_weights_[s] = weight[s];
  }
}

ceres::CostFunction* ElevationObjective::NewMotionDataCost(
    int pixel, const std::vector<int>& seen, double target_intensity,
    int window, const std::array<double, 9>& window_target,
    const PixelDataCost::Weights& weights,
    std::vector<double*>* parameter_blocks) {
  auto* cost = new MotionDataCost(cache_.get(), pixel, seen, target_intensity,
                                  window, window_target, weights);
  motion_costs_.push_back(cost);
  parameter_blocks->assign(1, &phi_[pixel]);
  for (int s : seen) parameter_blocks->push_back(motion_blocks_[s].data());
  return cost;
}

}  // namespace fls3d
