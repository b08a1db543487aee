// One frame's elevation map from a distilled network (`fls3d infer`), with the
// paper's self-supervised loss (Eq. 17) of the prediction on its triplet, so
// that a network's output is reported like the solver's (final cost) and can
// be compared with the flat map's (initial cost).
#ifndef FLS3D_DISTILL_NETWORK_INFERENCE_H_
#define FLS3D_DISTILL_NETWORK_INFERENCE_H_

#include <torch/script.h>

#include "distill/eae_net.h"
#include "distill/self_supervised_loss.h"
#include "distill/torch_warp.h"
#include "solver/elevation_problem.h"
#include "solver/image.h"

namespace fls3d {

struct NetworkElevation {
  Image elevation_rad;               // NaN outside the problem's mask
  int num_pixels = 0;                // mask pixels
  double inference_seconds = 0.0;    // the forward pass alone
  double initial_cost = 0.0;         // Eq. 17 loss of the zero-elevation map
  double final_cost = 0.0;           // Eq. 17 loss of the prediction
  double reconstruction_cost = 0.0;  // its L_r
  double smoothness_cost = 0.0;      // its L_s
};

// Runs `net` (a network, or its InferenceModule, described by `info`) on
// `problem.target` (and its sources, for a triplet network) and scores the
// result on the problem's sources. `warp` must be built from problem.sonar.
NetworkElevation InferElevation(torch::jit::Module& net, const EaeNetInfo& info,
                                const TorchSonarWarp& warp,
                                const ElevationProblemData& problem,
                                const SelfSupervisedLossOptions& loss);

}  // namespace fls3d

#endif  // FLS3D_DISTILL_NETWORK_INFERENCE_H_
