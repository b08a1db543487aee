// The distilled network: the paper's EAE-Net shape, a U-Net whose sigmoid
// output is mapped linearly onto the elevation aperture [-aperture/2,
// +aperture/2], sized for CPU training on small datasets.
//
// The network is a TorchScript module from the start (parameters registered
// on a torch::jit::Module, forward written in TorchScript and compiled with
// Module::define), so that the graph we train is the graph we save: `model.pt`
// loads in Python with `torch.jit.load` and takes an (N, 1, H, W) float image
// in [0, 1], returning (N, 1, H, W) elevations in radians.
//
// Inside forward: each image is standardized (zero mean, unit deviation) so
// that a sensor gain does not matter; two coordinate channels (row and column
// mapped to [-1, 1]) are appended, because a sonar's elevation depends on
// where in the fan a pixel lies (CoordConv); the input is padded by
// replication to a multiple of 2^(levels-1) and the output cropped back.
// Each level is two 3x3 convolutions with ELU; down by 2x2 max pooling, up by
// 2x2 transposed convolutions, skip connections by concatenation.
#ifndef FLS3D_DISTILL_EAE_NET_H_
#define FLS3D_DISTILL_EAE_NET_H_

#include <torch/script.h>
#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "solver/sonar_model.h"

namespace fls3d {

struct EaeNetOptions {
  int base_channels = 16;  // channels of the finest level, [1, 256]
  int levels = 4;          // resolution levels (levels-1 poolings), [1, 6]
  uint64_t seed = 1;       // initial weights

  // False, naming the field, when a value is out of range.
  bool Check(std::string* error) const;
};

// What a model file says about itself (its attributes).
struct EaeNetInfo {
  int version = 0;  // kEaeNetVersion of the writer
  int base_channels = 0;
  int levels = 0;
  int rows = 0;                    // the sonar it was trained for: H
  int cols = 0;                    // W
  double max_elevation_rad = 0.0;  // aperture / 2 [rad]
  int64_t num_parameters = 0;
};

constexpr int kEaeNetVersion = 1;

// A freshly initialized network for `sonar` (its size and aperture). Weights
// follow PyTorch's default convolution initialization, seeded.
torch::jit::Module BuildEaeNet(const EaeNetOptions& options,
                               const SonarGeometry& sonar);

// The trainable tensors of `net` (require grad).
std::vector<torch::Tensor> NetParameters(const torch::jit::Module& net);

// Sets the output bias so that an input-independent output equals
// `elevation_rad` (a good start: the labels' mean).
void SetOutputElevation(torch::jit::Module* net, double elevation_rad);

// Elevations (N, 1, H, W) [rad] of images (N, 1, H, W) in [0, 1].
torch::Tensor RunEaeNet(torch::jit::Module& net, const torch::Tensor& images);

// Reads the attributes. False with a message when `net` is not a fls3d
// network (e.g. an arbitrary TorchScript file).
bool ReadEaeNetInfo(const torch::jit::Module& net, EaeNetInfo* info,
                    std::string* error);

// False, naming the field, when `info` does not fit `sonar` (size, aperture).
bool CheckNetFitsSonar(const EaeNetInfo& info, const SonarGeometry& sonar,
                       const std::string& model_path, std::string* error);

// Model files (TorchScript archives), written atomically. Load errors name
// the file: missing, not a TorchScript archive, not a fls3d network.
bool SaveEaeNet(torch::jit::Module& net, const std::string& path,
                std::string* error);
bool LoadEaeNet(const std::string& path, torch::jit::Module* net,
                EaeNetInfo* info, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_DISTILL_EAE_NET_H_
