#include "datasets/albedo.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "datasets/noise.h"
#include "datasets/random.h"
#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

}  // namespace

bool AlbedoOptions::Check(std::string* error) const {
  if (!(mean >= 0.0 && mean <= 1.0)) {
    return Fail(error, "mean = " + Num(mean) + " must be in [0, 1]");
  }
  if (!(patch_size_m > 0.0)) {
    return Fail(error, "patch_size_m = " + Num(patch_size_m) + " must be > 0");
  }
  if (!(grain_size_m > 0.0)) {
    return Fail(error, "grain_size_m = " + Num(grain_size_m) + " must be > 0");
  }
  if (!(patch_amplitude >= 0.0 && patch_amplitude <= 1.0)) {
    return Fail(error, "patch_amplitude = " + Num(patch_amplitude) +
                           " must be in [0, 1]");
  }
  if (!(grain_amplitude >= 0.0 && grain_amplitude <= 1.0)) {
    return Fail(error, "grain_amplitude = " + Num(grain_amplitude) +
                           " must be in [0, 1]");
  }
  if (!(min >= 0.0 && min <= 1.0)) {
    return Fail(error, "min = " + Num(min) + " must be in [0, 1]");
  }
  if (!(max >= min && max <= 1.0)) {
    return Fail(error, "max = " + Num(max) + " must be in [min, 1]");
  }
  return true;
}

double AlbedoTexture::Reflectivity(double x, double y) const {
  OctaveOptions patch;
  patch.octaves = 3;
  OctaveOptions grain;
  grain.octaves = 2;
  const double p = Fbm(x / options_.patch_size_m, y / options_.patch_size_m,
                       patch, DeriveSeed(seed_, 1));
  const double g = Fbm(x / options_.grain_size_m, y / options_.grain_size_m,
                       grain, DeriveSeed(seed_, 2));
  const double v = options_.mean + options_.patch_amplitude * p +
                   options_.grain_amplitude * g;
  return std::min(std::max(v, options_.min), options_.max);
}

}  // namespace fls3d
