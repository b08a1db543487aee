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
// With num_sources > 0 the network also takes the triplet (sources and
// motions) and computes its photometric cost volume in TorchScript, as
// multi-view stereo networks do, so that a saved model needs nothing but
// torch. For K constant elevations φ_k = −b + (k + ½) 2b / K across the
// aperture (b = aperture / 2) and each source s, cost(s, k) = |I_t −
// Ĩ_s(φ_k)| per pixel, where Ĩ_s(φ_k) is the source warped into the target
// view at φ_k (Algorithm 1, as distill/torch_warp.h computes it), and 1 (the
// largest intensity difference) where the warp leaves the source's fan. The
// cost is lowest near the hypothesis the pixel's parallax supports, which is
// what the solver's sweep finds; the network learns to read it.
// Each level is two 3x3 convolutions with ELU; down by 2x2 max pooling, up by
// 2x2 transposed convolutions, skip connections by concatenation. At the
// coarsest level the features' means over range (per beam) and over the
// whole image are appended before one more convolution: elevation depends on
// the sensor's height and tilt, which only the whole fan reveals.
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
  // Inputs: 0 = the target image alone (the paper's EAE-Net); S > 0 = also
  // the photometric cost volume of its triplet's S sources
  // (above): the cost of `hypotheses` constant elevations, so that
  // the network sees the parallax the solver uses. [0, 4]
  int num_sources = 0;
  int hypotheses = 16;  // elevations of the cost volume, [2, 64]
  // The U-Net runs at 1/input_stride of the image's resolution (inputs
  // averaged, output upsampled bilinearly): 1, 2 or 4.
  int input_stride = 1;
  uint64_t seed = 1;  // initial weights

  // False, naming the field, when a value is out of range.
  bool Check(std::string* error) const;
};

// What a model file says about itself (its attributes).
struct EaeNetInfo {
  int version = 0;  // kEaeNetVersion of the writer
  int base_channels = 0;
  int levels = 0;
  int num_sources = 0;
  int hypotheses = 0;
  int input_stride = 0;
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

// Sets up LibTorch for our networks: flushes denormal floats to zero
// (ELU activations decaying towards zero otherwise slow every convolution
// several times as training goes on). Call once before training or
// inference.
void PrepareTorchRuntime();

// The trainable tensors of `net` (require grad).
std::vector<torch::Tensor> NetParameters(const torch::jit::Module& net);

// Sets the output bias so that an input-independent output equals
// `elevation_rad` (a good start: the labels' mean).
void SetOutputElevation(torch::jit::Module* net, double elevation_rad);

// Elevations (N, 1, H, W) [rad] of images (N, 1, H, W) in [0, 1]. A network
// with num_sources S > 0 also takes the triplet: sources (N, S, H, W) and
// their source_from_target motions, rotations (N, S, 3, 3) and translations
// (N, S, 3) [m]; it computes its cost volume itself. Pass the triplet
// exactly when the network has num_sources > 0.
torch::Tensor RunEaeNet(torch::jit::Module& net, const torch::Tensor& images,
                        const torch::Tensor& sources = {},
                        const torch::Tensor& rotations = {},
                        const torch::Tensor& translations = {});

// A copy of `net` for inference only: frozen (weights folded into the graph)
// and optimized as torch.jit.optimize_for_inference does (convolutions
// fused, oneDNN layouts): faster, with the same outputs to rounding
// (docs/measurements.md). Its attributes may be gone: keep the EaeNetInfo
// of `net`.
torch::jit::Module InferenceModule(const torch::jit::Module& net);

// The cost volume (N, S K, H, W) a network with num_sources > 0 computes
// from the same inputs (see the top of this file).
torch::Tensor RunCostVolume(torch::jit::Module& net,
                            const torch::Tensor& images,
                            const torch::Tensor& sources,
                            const torch::Tensor& rotations,
                            const torch::Tensor& translations);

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
