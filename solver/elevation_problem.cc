#include "solver/elevation_problem.h"

#include <cmath>

#include "util/check_error.h"

namespace fls3d {
namespace {

bool FiniteImage(const Image& image) {
  for (float v : image.values()) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

bool ElevationProblemData::Check(std::string* error) const {
  auto fail = [error](const std::string& message) {
    return check::Fail(error, message);
  };
  if (sonar == nullptr) return fail("sonar is null");
  const int rows = sonar->rows(), cols = sonar->cols();
  auto size = [](const Image& i) {
    return std::to_string(i.rows()) + "x" + std::to_string(i.cols());
  };
  const std::string expected =
      std::to_string(rows) + "x" + std::to_string(cols);
  if (target.rows() != rows || target.cols() != cols) {
    return fail("target image is " + size(target) + ", sonar is " + expected);
  }
  if (!FiniteImage(target)) return fail("target image has non-finite values");
  if (!mask.SameShape(rows, cols)) {
    return fail("mask is " + std::to_string(mask.rows()) + "x" +
                std::to_string(mask.cols()) + ", sonar is " + expected);
  }
  if (mask.Count() == 0) return fail("mask is empty: no pixel to solve");
  if (sources.empty()) return fail("no source image");
  for (size_t s = 0; s < sources.size(); ++s) {
    const std::string name = "source " + std::to_string(s);
    if (sources[s].image.rows() != rows || sources[s].image.cols() != cols) {
      return fail(name + " image is " + size(sources[s].image) + ", sonar is " +
                  expected);
    }
    if (!FiniteImage(sources[s].image)) {
      return fail(name + " image has non-finite values");
    }
    const Rigid3d& m = sources[s].source_from_target;
    if (!m.translation.allFinite() || !m.rotation.coeffs().allFinite() ||
        std::abs(m.rotation.norm() - 1.0) > 1e-6) {
      return fail(name + " motion is not a finite rigid transform");
    }
    const Eigen::Matrix<double, 6, 1>& sigma = sources[s].motion_prior_sigma;
    if (!sigma.allFinite() || (sigma.array() < 0.0).any() ||
        (sigma.any() && !(sigma.array() > 0.0).all())) {
      return fail(name + " motion_prior_sigma must be all zero or all > 0");
    }
  }
  return true;
}

}  // namespace fls3d
