#include "distill/eae_net.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "io/atomic_file.h"
#include "util/check_error.h"

namespace fls3d {
namespace {

int LevelChannels(const EaeNetOptions& options, int level) {
  return std::min(options.base_channels << level, 256);
}

// PyTorch's default initialization of a convolution (kaiming_uniform with
// a = sqrt(5)): weights and biases uniform in ±1/sqrt(fan_in).
void AddConv(torch::jit::Module* net, const std::string& name, int in, int out,
             int kernel, bool transposed) {
  const int fan_in = (transposed ? out : in) * kernel * kernel;
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  torch::Tensor weight = transposed ? torch::empty({in, out, kernel, kernel})
                                    : torch::empty({out, in, kernel, kernel});
  weight.uniform_(-bound, bound);
  torch::Tensor bias = torch::empty({out}).uniform_(-bound, bound);
  weight.set_requires_grad(true);
  bias.set_requires_grad(true);
  net->register_parameter(name + "_w", weight, /*is_buffer=*/false);
  net->register_parameter(name + "_b", bias, /*is_buffer=*/false);
}

std::string Conv(const std::string& in, const std::string& name) {
  return "torch.conv2d(" + in + ", self." + name + "_w, self." + name +
         "_b, [1, 1], [1, 1])";
}

// The TorchScript source of cost_volume (eae_net.h): Algorithm 1 at K
// constant elevations for every source, at the network's working resolution
// (pixels of input_stride x input_stride blocks, images averaged over the
// blocks), as distill/torch_warp.h computes it (the tests compare the two),
// so that the saved model needs nothing else.
//   image (N, 1, H, W); sources (N, S, H, W); rotation (N, S, 3, 3) and
//   translation (N, S, 3) of source_from_target -> cost (N, S K, H', W'),
//   H' = ceil(H / stride), W' = ceil(W / stride).
// Buffers (built from sonar.json): block_range (H') and block_azimuth (W'),
// the range and azimuth at the blocks' centres; beam_rad (W); and a table
// for ColOfAzimuth without a binary search: azimuth_segment[m] is the beam
// segment at azimuth azimuth_lo + m azimuth_step, a step finer than any beam
// spacing, so that one comparison with the next beam settles the segment.
constexpr char kCostVolumeSource[] = R"JIT(
def cost_volume(self, image, sources, rotation, translation):
    n = sources.size(0)
    s = sources.size(1)
    h = sources.size(2)
    w = sources.size(3)
    stride = self.input_stride
    k = self.hypotheses
    b = self.max_elevation_rad
    if stride > 1:
        image = torch.avg_pool2d(image, [stride, stride], [stride, stride],
                                 [0, 0], True, False)
        sources = torch.avg_pool2d(sources, [stride, stride],
                                   [stride, stride], [0, 0], True, False)
    hb = sources.size(2)
    wb = sources.size(3)
    step = 2.0 * b / k
    phi = torch.linspace(-b + 0.5 * step, b - 0.5 * step, k,
                         dtype=image.dtype).view(1, 1, k, 1, 1)
    r = self.block_range.view(1, 1, 1, hb, 1)
    a = self.block_azimuth.view(1, 1, 1, 1, wb)
    x = r * torch.cos(phi) * torch.cos(a)
    y = r * torch.cos(phi) * torch.sin(a)
    z = r * torch.sin(phi)
    m = rotation.view(n, s, 9, 1, 1, 1)
    t = translation.view(n, s, 3, 1, 1, 1)
    qx = m[:, :, 0] * x + m[:, :, 1] * y + m[:, :, 2] * z + t[:, :, 0]
    qy = m[:, :, 3] * x + m[:, :, 4] * y + m[:, :, 5] * z + t[:, :, 1]
    qz = m[:, :, 6] * x + m[:, :, 7] * y + m[:, :, 8] * z + t[:, :, 2]
    rho = torch.sqrt(qx * qx + qy * qy)
    range_s = torch.sqrt(rho * rho + qz * qz)
    azimuth = torch.atan2(qy, qx)
    row = (range_s - self.range_min_m) / self.range_step_m - 0.5
    cell = torch.clamp(((azimuth - self.azimuth_lo) / self.azimuth_step)
                       .floor().long(), 0, self.azimuth_segment.size(0) - 1)
    j = self.azimuth_segment[cell]
    j = torch.clamp(j + (azimuth >= self.beam_rad[j + 1]).long(), 0, w - 2)
    a0 = self.beam_rad[j]
    a1 = self.beam_rad[j + 1]
    col = j.to(image.dtype) + (azimuth - a0) / (a1 - a0)
    inside = ((qx > 0.0) & (row >= -0.5) & (row <= h - 0.5) & (col >= -0.5)
              & (col <= w - 0.5)
              & (torch.abs(qz) <= self.tan_max_elevation * rho))
    # Full-resolution source coordinates -> the blocks' grid.
    bcol = (col - 0.5 * (stride - 1)) / stride
    brow = (row - 0.5 * (stride - 1)) / stride
    grid = torch.stack([2.0 * bcol / (wb - 1) - 1.0,
                        2.0 * brow / (hb - 1) - 1.0],
                       -1).view(n * s, k * hb, wb, 2)
    warped = torch.grid_sampler(sources.reshape(n * s, 1, hb, wb), grid, 0, 1,
                                True).view(n, s, k, hb, wb)
    difference = torch.abs(warped - image.view(n, 1, 1, hb, wb))
    cost = torch.where(inside, difference, torch.ones_like(difference))
    return cost.view(n, s * k, hb, wb)
)JIT";

// The TorchScript source of forward for `options`. Longer than our other
// functions because it is one program's text, written out in the order
// TorchScript runs it (encoder, context, decoder, output); split into C++
// pieces it would no longer read as the network it defines.
std::string ForwardSource(const EaeNetOptions& options) {
  const int levels = options.levels;
  const int stride = options.input_stride;
  const int multiple = stride << (levels - 1);
  std::ostringstream s;
  if (options.num_sources == 0) {
    s << "def forward(self, image):\n";
  } else {
    s << "def forward(self, image, sources, rotation, translation):\n"
         "    cost = self.cost_volume(image, sources, rotation, translation)\n";
  }
  s << "    n = image.size(0)\n"
       "    h = image.size(2)\n"
       "    w = image.size(3)\n"
       "    mean = torch.mean(image, [2, 3], True)\n"
       "    std = torch.std(image, [2, 3], False, True)\n"
       "    x = (image - mean) / (std + 1e-3)\n"
       "    rows = torch.linspace(-1.0, 1.0, h, dtype=image.dtype)"
       ".view(1, 1, h, 1).expand(n, 1, h, w)\n"
       "    cols = torch.linspace(-1.0, 1.0, w, dtype=image.dtype)"
       ".view(1, 1, 1, w).expand(n, 1, h, w)\n";
  if (options.num_sources == 0) {
    s << "    x = torch.cat([x, rows, cols], 1)\n";
  } else {
    s << "    x = torch.cat([x, rows, cols], 1)\n";
  }
  s << "    ph = (" << multiple << " - h % " << multiple << ") % " << multiple
    << "\n"
    << "    pw = (" << multiple << " - w % " << multiple << ") % " << multiple
    << "\n"
    << "    if ph > 0 or pw > 0:\n"
       "        x = torch.replication_pad2d(x, [0, pw, 0, ph])\n";
  if (stride > 1) {
    s << "    x = torch.avg_pool2d(x, [" << stride << ", " << stride << "], ["
      << stride << ", " << stride << "])\n";
  }
  if (options.num_sources > 0) {
    // The photometric cost of each elevation hypothesis and source, at the
    // working resolution, in the target's standardized units, padded as x.
    s << "    cost = cost / (std + 1e-3)\n"
         "    if cost.size(2) < x.size(2) or cost.size(3) < x.size(3):\n"
         "        cost = torch.replication_pad2d(cost, [0, x.size(3) - "
         "cost.size(3), 0, x.size(2) - cost.size(2)])\n"
         "    x = torch.cat([x, cost], 1)\n";
  }
  for (int l = 0; l < levels; ++l) {
    const std::string e = "e" + std::to_string(l);
    const std::string in = l == 0
                               ? "x"
                               : "torch.max_pool2d(e" + std::to_string(l - 1) +
                                     ", [2, 2], [2, 2])";
    const std::string name = "enc" + std::to_string(l);
    s << "    " << e << " = torch.elu(" << Conv(in, name + "_0") << ")\n";
    s << "    " << e << " = torch.elu(" << Conv(e, name + "_1") << ")\n";
  }
  // Context at the coarsest level: the mean of its features over range (per
  // beam) and over the whole image, broadcast back. A pixel's elevation
  // depends on the sensor's height and tilt, which only the whole fan shows
  // (where the seafloor enters and leaves the beam).
  const std::string last = "e" + std::to_string(levels - 1);
  s << "    d = torch.cat([" << last << ", torch.mean(" << last
    << ", [2], True).expand_as(" << last << "), torch.mean(" << last
    << ", [2, 3], True).expand_as(" << last << ")], 1)\n";
  s << "    d = torch.elu(" << Conv("d", "context") << ")\n";
  for (int l = levels - 2; l >= 0; --l) {
    const std::string up = "up" + std::to_string(l);
    const std::string name = "dec" + std::to_string(l);
    s << "    d = torch.conv_transpose2d(d, self." << up << "_w, self." << up
      << "_b, [2, 2])\n";
    s << "    d = torch.cat([d, e" << l << "], 1)\n";
    s << "    d = torch.elu(" << Conv("d", name + "_0") << ")\n";
    s << "    d = torch.elu(" << Conv("d", name + "_1") << ")\n";
  }
  s << "    z = " << Conv("d", "out") << "\n";
  if (stride > 1) {
    s << "    z = torch.upsample_bilinear2d(z, [h + ph, w + pw], False, None, "
         "None)\n";
  }
  s << "    z = z[:, :, 0:h, 0:w]\n"
       "    return (torch.sigmoid(z) * 2.0 - 1.0) * self.max_elevation_rad\n";
  return s.str();
}

}  // namespace

bool EaeNetOptions::Check(std::string* error) const {
  using check::Fail;
  if (base_channels < 1 || base_channels > 256) {
    return Fail(error, "base_channels = " + std::to_string(base_channels) +
                           " is outside [1, 256]");
  }
  if (levels < 1 || levels > 6) {
    return Fail(error,
                "levels = " + std::to_string(levels) + " is outside [1, 6]");
  }
  if (hypotheses < 2 || hypotheses > 64) {
    return Fail(error, "hypotheses = " + std::to_string(hypotheses) +
                           " is outside [2, 64]");
  }
  if (input_stride != 1 && input_stride != 2 && input_stride != 4) {
    return Fail(error, "input_stride = " + std::to_string(input_stride) +
                           " is not 1, 2 or 4");
  }
  if (num_sources < 0 || num_sources > 4) {
    return Fail(error, "num_sources = " + std::to_string(num_sources) +
                           " is outside [0, 4]");
  }
  return true;
}

namespace {

// The U-Net's convolutions: two per encoder level, the context layer, an
// up-convolution and two per decoder level, the output.
void AddLayers(const EaeNetOptions& options, torch::jit::Module* net) {
  // Image, row, column, and the cost volume's channels.
  const int kInputChannels = 3 + options.num_sources * options.hypotheses;
  for (int l = 0; l < options.levels; ++l) {
    const int in = l == 0 ? kInputChannels : LevelChannels(options, l - 1);
    const int out = LevelChannels(options, l);
    const std::string name = "enc" + std::to_string(l);
    AddConv(net, name + "_0", in, out, 3, false);
    AddConv(net, name + "_1", out, out, 3, false);
  }
  const int coarsest = LevelChannels(options, options.levels - 1);
  AddConv(net, "context", 3 * coarsest, coarsest, 3, false);
  for (int l = options.levels - 2; l >= 0; --l) {
    const int coarse = LevelChannels(options, l + 1);
    const int fine = LevelChannels(options, l);
    AddConv(net, "up" + std::to_string(l), coarse, fine, 2, true);
    const std::string name = "dec" + std::to_string(l);
    AddConv(net, name + "_0", 2 * fine, fine, 3, false);
    AddConv(net, name + "_1", fine, fine, 3, false);
  }
  AddConv(net, "out", LevelChannels(options, 0), 1, 3, false);
}

// What the network was built for (EaeNetInfo reads these back).
void RegisterAttributes(const EaeNetOptions& options,
                        const SonarGeometry& sonar, torch::jit::Module* net) {
  const double max_elevation = DegToRad(sonar.elevation_aperture_deg) / 2.0;
  net->register_attribute("max_elevation_rad", c10::FloatType::get(),
                          max_elevation);
  for (const auto& [name, value] : std::vector<std::pair<const char*, int>>{
           {"fls3d_version", kEaeNetVersion},
           {"base_channels", options.base_channels},
           {"levels", options.levels},
           {"num_sources", options.num_sources},
           {"hypotheses", options.hypotheses},
           {"input_stride", options.input_stride},
           {"num_rows", sonar.num_range_bins},
           {"num_cols", sonar.num_beams}}) {
    net->register_attribute(name, c10::IntType::get(),
                            static_cast<int64_t>(value));
  }
}

// The sonar tables the cost volume's TorchScript uses: block centres in
// range and azimuth, the beam azimuths and a segment lookup over them.
void AddCostVolumeTables(const EaeNetOptions& options,
                         const SonarGeometry& sonar, torch::jit::Module* net) {
  const SonarModel model(sonar);
  const int stride = options.input_stride;
  const int hb = (model.rows() + stride - 1) / stride;
  const int wb = (model.cols() + stride - 1) / stride;
  const double centre = 0.5 * (stride - 1);  // of a block, in pixels
  torch::Tensor block_range = torch::empty({hb});
  torch::Tensor block_azimuth = torch::empty({wb});
  for (int i = 0; i < hb; ++i) {
    block_range[i] = model.RangeOfRow(stride * i + centre);
  }
  for (int j = 0; j < wb; ++j) {
    block_azimuth[j] = model.AzimuthOfCol(stride * j + centre);
  }
  const std::vector<double>& beams = model.beam_azimuths_rad();
  torch::Tensor beam_rad = torch::empty({model.cols()});
  double min_spacing = beams[1] - beams[0];
  for (int j = 0; j < model.cols(); ++j) {
    beam_rad[j] = beams[j];
    if (j > 0) min_spacing = std::min(min_spacing, beams[j] - beams[j - 1]);
  }
  // The segment table covers the inner beams; beyond them the outer
  // segments extrapolate (clamped cells).
  const double lo = beams.front(), hi = beams.back();
  const double step = min_spacing / 4.0;
  const int cells = static_cast<int>(std::ceil((hi - lo) / step)) + 1;
  torch::Tensor segment = torch::empty({cells}, torch::kLong);
  int j = 0;
  for (int m = 0; m < cells; ++m) {
    const double az = lo + m * step;
    while (j + 1 < model.cols() - 1 && beams[j + 1] <= az) ++j;
    segment[m] = std::min(j, model.cols() - 2);
  }
  net->register_buffer("block_range", block_range);
  net->register_buffer("block_azimuth", block_azimuth);
  net->register_buffer("beam_rad", beam_rad);
  net->register_buffer("azimuth_segment", segment);
  net->register_attribute("azimuth_lo", c10::FloatType::get(), lo);
  net->register_attribute("azimuth_step", c10::FloatType::get(), step);
  net->register_attribute("range_min_m", c10::FloatType::get(),
                          sonar.range_min_m);
  net->register_attribute("range_step_m", c10::FloatType::get(),
                          model.range_resolution_m());
  net->register_attribute("tan_max_elevation", c10::FloatType::get(),
                          std::tan(model.max_elevation_rad()));
}

}  // namespace

torch::jit::Module BuildEaeNet(const EaeNetOptions& options,
                               const SonarGeometry& sonar) {
  std::string error;
  CHECK(options.Check(&error)) << error;
  torch::manual_seed(options.seed);
  torch::jit::Module net("EaeNet");
  AddLayers(options, &net);
  RegisterAttributes(options, sonar, &net);
  if (options.num_sources > 0) {
    AddCostVolumeTables(options, sonar, &net);
    net.define(kCostVolumeSource);
  }
  net.define(ForwardSource(options));
  return net;
}

void PrepareTorchRuntime() { at::globalContext().setFlushDenormal(true); }

std::vector<torch::Tensor> NetParameters(const torch::jit::Module& net) {
  std::vector<torch::Tensor> parameters;
  for (const torch::Tensor& p : net.parameters()) {
    p.set_requires_grad(true);
    parameters.push_back(p);
  }
  return parameters;
}

void SetOutputElevation(torch::jit::Module* net, double elevation_rad) {
  const double bound = net->attr("max_elevation_rad").toDouble();
  const double fraction =
      std::clamp((elevation_rad / bound + 1.0) / 2.0, 0.01, 0.99);
  torch::NoGradGuard no_grad;
  net->attr("out_b").toTensor().fill_(std::log(fraction / (1.0 - fraction)));
}

torch::Tensor RunEaeNet(torch::jit::Module& net, const torch::Tensor& images,
                        const torch::Tensor& sources,
                        const torch::Tensor& rotations,
                        const torch::Tensor& translations) {
  if (!sources.defined()) return net.forward({images}).toTensor();
  return net.forward({images, sources, rotations, translations}).toTensor();
}

torch::jit::Module InferenceModule(const torch::jit::Module& net) {
  torch::jit::Module copy = net.clone();
  copy.eval();
  torch::jit::Module frozen = torch::jit::freeze(copy);
  return torch::jit::optimize_for_inference(frozen);
}

torch::Tensor RunCostVolume(torch::jit::Module& net,
                            const torch::Tensor& images,
                            const torch::Tensor& sources,
                            const torch::Tensor& rotations,
                            const torch::Tensor& translations) {
  return net.run_method("cost_volume", images, sources, rotations, translations)
      .toTensor();
}

bool ReadEaeNetInfo(const torch::jit::Module& net, EaeNetInfo* info,
                    std::string* error) {
  for (const char* name :
       {"fls3d_version", "base_channels", "levels", "num_sources", "hypotheses",
        "input_stride", "num_rows", "num_cols", "max_elevation_rad"}) {
    if (!net.hasattr(name)) {
      *error = std::string("not a fls3d network (no attribute '") + name + "')";
      return false;
    }
  }
  info->version = static_cast<int>(net.attr("fls3d_version").toInt());
  if (info->version != kEaeNetVersion) {
    *error = "fls3d_version = " + std::to_string(info->version) +
             " is not the supported version " + std::to_string(kEaeNetVersion);
    return false;
  }
  info->base_channels = static_cast<int>(net.attr("base_channels").toInt());
  info->levels = static_cast<int>(net.attr("levels").toInt());
  info->num_sources = static_cast<int>(net.attr("num_sources").toInt());
  info->hypotheses = static_cast<int>(net.attr("hypotheses").toInt());
  info->input_stride = static_cast<int>(net.attr("input_stride").toInt());
  info->rows = static_cast<int>(net.attr("num_rows").toInt());
  info->cols = static_cast<int>(net.attr("num_cols").toInt());
  info->max_elevation_rad = net.attr("max_elevation_rad").toDouble();
  info->num_parameters = 0;
  for (const torch::Tensor& p : net.parameters()) {
    info->num_parameters += p.numel();
  }
  return true;
}

bool CheckNetFitsSonar(const EaeNetInfo& info, const SonarGeometry& sonar,
                       const std::string& model_path, std::string* error) {
  if (info.rows != sonar.num_range_bins || info.cols != sonar.num_beams) {
    *error = model_path + ": the network was trained on " +
             std::to_string(info.rows) + " x " + std::to_string(info.cols) +
             " images; sonar.json num_range_bins x num_beams = " +
             std::to_string(sonar.num_range_bins) + " x " +
             std::to_string(sonar.num_beams);
    return false;
  }
  const double bound = DegToRad(sonar.elevation_aperture_deg) / 2.0;
  if (std::abs(info.max_elevation_rad - bound) > 1e-6) {
    *error = model_path +
             ": max_elevation_rad = " + std::to_string(info.max_elevation_rad) +
             " does not match sonar.json elevation_aperture_deg / 2 = " +
             std::to_string(bound) + " rad";
    return false;
  }
  return true;
}

bool SaveEaeNet(torch::jit::Module& net, const std::string& path,
                std::string* error) {
  std::ostringstream bytes;
  try {
    net.save(bytes);
  } catch (const c10::Error& e) {
    *error = path + ": cannot serialize the network: " +
             std::string(e.what_without_backtrace());
    return false;
  }
  return WriteFileAtomically(path, bytes.str(), error);
}

bool LoadEaeNet(const std::string& path, torch::jit::Module* net,
                EaeNetInfo* info, std::string* error) {
  std::string bytes;
  if (!ReadFileToString(path, &bytes, error)) return false;
  std::istringstream in(bytes);
  try {
    *net = torch::jit::load(in);
  } catch (const std::exception& e) {
    std::string what = e.what();
    what = what.substr(0, what.find('\n'));
    *error = path + ": not a TorchScript model (" + what + ")";
    return false;
  }
  std::string why;
  if (!ReadEaeNetInfo(*net, info, &why)) {
    *error = path + ": " + why;
    return false;
  }
  return true;
}

}  // namespace fls3d
