#include "distill/eae_net.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/atomic_file.h"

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

// The TorchScript source of forward for `options`.
std::string ForwardSource(const EaeNetOptions& options) {
  const int levels = options.levels;
  const int multiple = 1 << (levels - 1);
  std::ostringstream s;
  s << "def forward(self, image):\n"
       "    n = image.size(0)\n"
       "    h = image.size(2)\n"
       "    w = image.size(3)\n"
       "    mean = torch.mean(image, [2, 3], True)\n"
       "    std = torch.std(image, [2, 3], False, True)\n"
       "    x = (image - mean) / (std + 1e-3)\n"
       "    rows = torch.linspace(-1.0, 1.0, h, dtype=image.dtype)"
       ".view(1, 1, h, 1).expand(n, 1, h, w)\n"
       "    cols = torch.linspace(-1.0, 1.0, w, dtype=image.dtype)"
       ".view(1, 1, 1, w).expand(n, 1, h, w)\n"
       "    x = torch.cat([x, rows, cols], 1)\n"
    << "    ph = (" << multiple << " - h % " << multiple << ") % " << multiple
    << "\n"
    << "    pw = (" << multiple << " - w % " << multiple << ") % " << multiple
    << "\n"
    << "    if ph > 0 or pw > 0:\n"
       "        x = torch.replication_pad2d(x, [0, pw, 0, ph])\n";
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
  s << "    d = e" << levels - 1 << "\n";
  for (int l = levels - 2; l >= 0; --l) {
    const std::string up = "up" + std::to_string(l);
    const std::string name = "dec" + std::to_string(l);
    s << "    d = torch.conv_transpose2d(d, self." << up << "_w, self." << up
      << "_b, [2, 2])\n";
    s << "    d = torch.cat([d, e" << l << "], 1)\n";
    s << "    d = torch.elu(" << Conv("d", name + "_0") << ")\n";
    s << "    d = torch.elu(" << Conv("d", name + "_1") << ")\n";
  }
  s << "    z = " << Conv("d", "out") << "\n"
    << "    z = z[:, :, 0:h, 0:w]\n"
       "    return (torch.sigmoid(z) * 2.0 - 1.0) * self.max_elevation_rad\n";
  return s.str();
}

}  // namespace

bool EaeNetOptions::Check(std::string* error) const {
  if (base_channels < 1 || base_channels > 256) {
    *error = "base_channels = " + std::to_string(base_channels) +
             " is outside [1, 256]";
    return false;
  }
  if (levels < 1 || levels > 6) {
    *error = "levels = " + std::to_string(levels) + " is outside [1, 6]";
    return false;
  }
  return true;
}

torch::jit::Module BuildEaeNet(const EaeNetOptions& options,
                               const SonarGeometry& sonar) {
  std::string error;
  CHECK(options.Check(&error)) << error;
  torch::manual_seed(options.seed);
  torch::jit::Module net("EaeNet");
  constexpr int kInputChannels = 3;  // image, row, column
  for (int l = 0; l < options.levels; ++l) {
    const int in = l == 0 ? kInputChannels : LevelChannels(options, l - 1);
    const int out = LevelChannels(options, l);
    const std::string name = "enc" + std::to_string(l);
    AddConv(&net, name + "_0", in, out, 3, false);
    AddConv(&net, name + "_1", out, out, 3, false);
  }
  for (int l = options.levels - 2; l >= 0; --l) {
    const int coarse = LevelChannels(options, l + 1);
    const int fine = LevelChannels(options, l);
    AddConv(&net, "up" + std::to_string(l), coarse, fine, 2, true);
    const std::string name = "dec" + std::to_string(l);
    AddConv(&net, name + "_0", 2 * fine, fine, 3, false);
    AddConv(&net, name + "_1", fine, fine, 3, false);
  }
  AddConv(&net, "out", LevelChannels(options, 0), 1, 3, false);

  const double max_elevation = DegToRad(sonar.elevation_aperture_deg) / 2.0;
  net.register_attribute("max_elevation_rad", c10::FloatType::get(),
                         max_elevation);
  net.register_attribute("fls3d_version", c10::IntType::get(),
                         static_cast<int64_t>(kEaeNetVersion));
  net.register_attribute("base_channels", c10::IntType::get(),
                         static_cast<int64_t>(options.base_channels));
  net.register_attribute("levels", c10::IntType::get(),
                         static_cast<int64_t>(options.levels));
  net.register_attribute("num_rows", c10::IntType::get(),
                         static_cast<int64_t>(sonar.num_range_bins));
  net.register_attribute("num_cols", c10::IntType::get(),
                         static_cast<int64_t>(sonar.num_beams));
  net.define(ForwardSource(options));
  return net;
}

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

torch::Tensor RunEaeNet(torch::jit::Module& net, const torch::Tensor& images) {
  return net.forward({images}).toTensor();
}

bool ReadEaeNetInfo(const torch::jit::Module& net, EaeNetInfo* info,
                    std::string* error) {
  for (const char* name : {"fls3d_version", "base_channels", "levels",
                           "num_rows", "num_cols", "max_elevation_rad"}) {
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
