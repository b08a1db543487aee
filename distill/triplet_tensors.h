// Solver data as LibTorch tensors: images, masks, and one triplet's problem
// (solver/elevation_problem.h), in the shapes the network, the torch warp
// and the self-supervised loss take. Every tensor is a float copy.
#ifndef FLS3D_DISTILL_TRIPLET_TENSORS_H_
#define FLS3D_DISTILL_TRIPLET_TENSORS_H_

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "solver/elevation_problem.h"
#include "solver/image.h"
#include "solver/mask.h"

namespace fls3d {

// (1, H, W) copy of `image`.
torch::Tensor ImageTensor(const Image& image);

// (1, rows, cols) 0/1 of the mask (non-zero = 1).
torch::Tensor MaskTensor(const Mask& mask);

struct TripletTensors {
  torch::Tensor target;        // (1, H, W)
  torch::Tensor mask;          // (1, H, W) 0/1
  torch::Tensor sources;       // (S, 1, H, W)
  torch::Tensor rotations;     // (S, 3, 3) source_from_target
  torch::Tensor translations;  // (S, 3) [m]
};

TripletTensors ToTensors(const ElevationProblemData& problem);

}  // namespace fls3d

#endif  // FLS3D_DISTILL_TRIPLET_TENSORS_H_
