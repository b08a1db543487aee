// The cost of one frame (the paper's Eq. 15-17, as documented in
// elevation_solver.h) over a given set of elevation unknowns: a Ceres
// problem the solver refines a start with, or the same blocks as terms the
// diagnosis (elevation_diagnosis.h) evaluates to take the cost's curvature
// at a solution or at the truth.
#ifndef FLS3D_SOLVER_ELEVATION_OBJECTIVE_H_
#define FLS3D_SOLVER_ELEVATION_OBJECTIVE_H_

#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "solver/elevation_problem.h"
#include "solver/elevation_solver.h"
#include "solver/inverse_warp.h"
#include "solver/motion_block.h"
#include "solver/motion_data_cost.h"
#include "solver/pixel_data_cost.h"
#include "solver/unknown_index.h"
#include "solver/warp_cache.h"

namespace fls3d {

// Two layouts of the same cost. Per-pixel blocks (the default): one data
// block (PixelDataCost, or MotionDataCost with refine_motion) per pixel and
// one smoothness block (SmoothnessEdgeCost) per edge to the next pixel in
// range and in azimuth, the L1 folded into the residuals. Per-term blocks: one
// block per term, source and neighbour, with Ceres loss functions; they hold
// the plain autodiff functors (without the warp cache, the independent
// reference the cache is tested against) and the 9-parameter SSIM windows
// (ssim_constant_elevation_window off), which the per-pixel blocks cannot
// express.
class ElevationObjective {
 public:
  // Where the residual blocks live. kCeresProblem: in a ceres::Problem, to
  // solve. kTermsOnly: only in the objective's own terms (below), evaluated
  // block by block; the diagnosis never runs Ceres, and adding 150k blocks
  // to a Problem and destroying it again was 12% of its instructions.
  enum class Holding { kCeresProblem, kTermsOnly };

  // One residual block as built: its cost, its loss (nullptr: none) and its
  // parameter blocks, valid while the objective lives.
  struct Term {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    double* const* parameters;
    int num_parameters;
  };

  // `index`: the unknowns (image pixels -> index into `phi`); `phi`: their
  // start values, within ±aperture/2. Which sources see a pixel is decided
  // at these values. `options` must pass Check() and `data` must outlive
  // this.
  // With options.refine_motion, `motion_start` (one per source, or empty =
  // the data's motions) starts the motion blocks; the prior stays centred on
  // the data's motions.
  ElevationObjective(const ElevationSolverOptions& options,
                     const ElevationProblemData& data, UnknownIndex index,
                     std::vector<double> phi,
                     const std::vector<Rigid3d>& motion_start = {},
                     Holding holding = Holding::kCeresProblem);
  ElevationObjective(const ElevationObjective&) = delete;
  ElevationObjective& operator=(const ElevationObjective&) = delete;

  Holding holding() const {
    return problem_ != nullptr ? Holding::kCeresProblem : Holding::kTermsOnly;
  }
  // kCeresProblem only. It does not own cost functions: a caller that adds
  // a block keeps its cost.
  ceres::Problem& problem();
  // The unknowns (the parameter blocks, one double each).
  std::vector<double>& phi() { return phi_; }
  const std::vector<double>& phi() const { return phi_; }
  const UnknownIndex& index() const { return index_; }
  WarpCache& cache() { return *cache_; }
  const WarpCache& cache() const { return *cache_; }
  // One per source (the cache's).
  const std::vector<InverseWarp>& warps() const { return warps_; }

  // Blocks of the data terms (photometric and SSIM) and of the smoothness.
  const std::vector<ceres::ResidualBlockId>& data_blocks() const {
    return data_blocks_;
  }
  // Per residual row of the data blocks, or the data terms (in their order,
  // as Problem::Evaluate lays them out): 1 where the row is an observation (a
  // source that sees the pixel, with a term of non-zero weight), 0 where a
  // per-pixel block pads its fixed layout (an unseen source, a pixel
  // without a complete SSIM window) with a zero residual.
  const std::vector<uint8_t>& data_row_observed() const {
    return data_row_observed_;
  }
  const std::vector<ceres::ResidualBlockId>& smoothness_blocks() const {
    return smoothness_blocks_;
  }
  // kTermsOnly: the same blocks as terms, in the same order. The block
  // lists above are empty with kTermsOnly, these with kCeresProblem.
  int num_data_terms() const { return static_cast<int>(data_terms_.size()); }
  Term data_term(int i) const { return MakeTerm(data_terms_[i]); }
  int num_smoothness_terms() const {
    return static_cast<int>(smoothness_terms_.size());
  }
  Term smoothness_term(int i) const { return MakeTerm(smoothness_terms_[i]); }

  // refine_motion: the motion blocks (one per source, motion_block.h) and
  // their prior residual blocks (6 residuals each, unit-σ).
  std::vector<MotionBlock>& motion_blocks() { return motion_blocks_; }
  const std::vector<ceres::ResidualBlockId>& motion_prior_blocks() const {
    return motion_prior_blocks_;
  }
  // Their prior σ (ω rad, t m), per source.
  const std::vector<MotionVector>& motion_prior_sigma() const {
    return motion_prior_sigma_;
  }
  // Multiplies source s's prior cost by weight[s] > 0 (on top of
  // options.motion_prior_weight); motion_prior_weight.h chooses it.
  void SetMotionPriorWeights(const std::vector<double>& weight);
  const std::vector<double>& motion_prior_weights() const {
    return motion_prior_weights_;
  }
  const ElevationProblemData& data() const { return data_; }

  // While `exact` is true the reweighted blocks (options.reweighted_steps)
  // evaluate the robust L1 terms in their exact form, in the same residual
  // layout and at the same cost (robust_l1.h): the Jacobian a Laplace
  // approximation or a residual variance needs. Off again for the steps.
  void LinearizeExactly(bool exact) { linearize_exact_ = exact; }

  // Fits the photometric compensation's gains at the current elevations
  // (elevation_solver.h; needs use_warp_cache).
  void FitCompensation();

  // The per-term costs at the current elevations (SSIM without its ε²/2
  // constants); refreshes the cache.
  void TermCosts(double* photometric, double* ssim, double* smoothness);

 private:
  // The SSIM window centred at a pixel, when all nine of its pixels are
  // unknowns: their unknowns and target intensities (row-major 3x3).
  struct Window {
    std::array<int, 9> unknown;
    std::array<double, 9> target;
  };

  // A term's record: its parameter blocks are term_parameters_[first,
  // first + count).
  struct TermRecord {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    int first, count;
  };
  Term MakeTerm(const TermRecord& record) const {
    return {record.cost, record.loss, term_parameters_.data() + record.first,
            record.count};
  }

  // Construction stages, in order.
  void MakeWarpCache(const std::vector<Rigid3d>& motion_start);
  void MakeProblem(Holding holding);
  // Keeps `cost` in costs_ and adds its residual block: to the problem (the
  // id to `blocks`), or with kTermsOnly as a term to `terms` (none when
  // null).
  void AddBlock(std::unique_ptr<ceres::CostFunction> cost,
                ceres::LossFunction* loss, double* const* parameters,
                int num_parameters, std::vector<ceres::ResidualBlockId>* blocks,
                std::vector<TermRecord>* terms);
  void FindSeenSources();
  void AddPerPixelBlocks();
  void AddPerTermBlocks();
  void Finish();

  bool SsimOn() const;
  // The robust L1 terms in the reweighted form (robust_l1.h): the solver's
  // steps. LinearizeExactly switches them to the exact form for the
  // motions' posterior and prior weight.
  bool Reweighted() const { return options_.reweighted_steps; }
  bool UsesPerPixelBlocks() const;
  bool CompleteWindow(int row, int col, Window* window) const;
  // A ScaledLoss(SoftLOneLoss(scale), weight / scale), owned here: the cost
  // w |r| above the scale.
  ceres::LossFunction* NewL1Loss(double weight, double scale);
  // Per-pixel blocks of unknown v.
  void AddPixelDataBlock(int v);
  void AddSmoothnessEdges(int v);
  // Per-term blocks of unknown v.
  void AddPhotometricTerms(int v, ceres::LossFunction* loss);
  void AddSsimTerms(int v);
  void AddSmoothnessTerms(int v, ceres::LossFunction* loss);
  // The unknown of the next pixel in range (row) or azimuth (column) from
  // unknown v (step (1, 0) or (0, 1)), or kNotSolved.
  int NextUnknown(int v, int row_step, int col_step) const;
  // Eq. 16's edge weight between unknown v and u, per aperture.
  double EdgeWeight(int v, int u) const;

  const ElevationSolverOptions options_;
  const ElevationProblemData& data_;
  UnknownIndex index_;
  std::vector<double> phi_;
  std::vector<InverseWarp> warps_;
  std::vector<const Image*> source_images_;
  std::unique_ptr<WarpCache> cache_;
  std::vector<std::unique_ptr<ceres::LossFunction>> losses_;
  // Every block's cost function, owned here rather than by the Problem:
  // Ceres keeps the costs it owns in a reference-counted std::map, one
  // node per block (1% of a labelled frame, built and torn down).
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  std::unique_ptr<ceres::Problem> problem_;  // null with kTermsOnly
  std::vector<double*> term_parameters_;
  std::vector<TermRecord> photometric_terms_, ssim_terms_, smoothness_terms_,
      data_terms_;
  // Per unknown, the sources that see it at its start elevation.
  std::vector<std::vector<int>> seen_by_;
  // Constant-elevation SSIM windows (the cache's EnableWindows): their
  // nine unknowns.
  std::vector<std::array<int, 9>> windows_;
  std::vector<ceres::ResidualBlockId> photometric_blocks_, ssim_blocks_,
      smoothness_blocks_, data_blocks_;
  std::vector<uint8_t> data_row_observed_;
  bool linearize_exact_ = false;  // LinearizeExactly; the blocks read it
  std::vector<const PixelDataCost*> data_costs_;
  // Motion refinement (elevation_objective_motion.cc).
  void AddMotionBlocks(const std::vector<Rigid3d>& motion_start);
  ceres::CostFunction* NewMotionDataCost(
      int pixel, const std::vector<int>& seen, double target_intensity,
      int window, const std::array<double, 9>& window_target,
      const PixelDataCost::Weights& weights,
      std::vector<double*>* parameter_blocks);
  std::vector<MotionBlock> motion_blocks_;
  std::unique_ptr<SE3Manifold> motion_manifold_;
  std::vector<ceres::ResidualBlockId> motion_prior_blocks_;
  std::vector<MotionVector> motion_prior_sigma_;
  std::vector<ceres::LossFunctionWrapper*> motion_prior_losses_;  // in losses_
  std::vector<double> motion_prior_weights_;
  std::vector<const MotionDataCost*> motion_costs_;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ELEVATION_OBJECTIVE_H_
