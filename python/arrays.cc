// numpy <-> fls3d conversions of the Python module (bindings.h).
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

#include "io/sequence.h"
#include "python/bindings.h"

namespace fls3d {
namespace python {
namespace {

std::string ShapeText(const py::array& array) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) {
    s << (d ? ", " : "") << array.shape(d);
  }
  s << (array.ndim() == 1 ? ",)" : ")");
  return s.str();
}

void CheckShape(const py::array& array, const SonarModel& sonar,
                const std::string& what) {
  if (array.ndim() != 2 || array.shape(0) != sonar.rows() ||
      array.shape(1) != sonar.cols()) {
    std::ostringstream s;
    s << what << ": shape " << ShapeText(array) << " must be the sonar's ("
      << sonar.rows() << ", " << sonar.cols() << ")";
    throw py::value_error(s.str());
  }
}

// Per source refine_motion's prior σ; None = zeros (the options' σ).
void SetMotionPriorSigma(const py::object& motion_prior_sigma,
                         ElevationProblemData* data) {
  if (motion_prior_sigma.is_none()) return;
  const auto sigmas = motion_prior_sigma.cast<py::sequence>();
  if (sigmas.size() != data->sources.size()) {
    throw py::value_error(
        "motion_prior_sigma must have one entry per source (" +
        std::to_string(data->sources.size()) + "), not " +
        std::to_string(sigmas.size()));
  }
  for (size_t s = 0; s < sigmas.size(); ++s) {
    const auto v =
        py::array_t<double, py::array::c_style | py::array::forcecast>(
            sigmas[s]);
    if (v.ndim() != 1 || v.shape(0) != 6) {
      throw py::value_error("motion_prior_sigma[" + std::to_string(s) +
                            "]: shape " + ShapeText(v) +
                            " must be (6,) (wx, wy, wz [rad], tx, ty, tz [m])");
    }
    for (int k = 0; k < 6; ++k) {
      data->sources[s].motion_prior_sigma[k] = v.at(k);
    }
  }
}

}  // namespace

Image ImageFromArray(const FloatArray& array, const SonarModel& sonar,
                     const std::string& what) {
  CheckShape(array, sonar, what);
  Image image(sonar.rows(), sonar.cols());
  std::copy(array.data(), array.data() + image.size(), image.data());
  return image;
}

py::array_t<float> ArrayFromImage(Image image) {
  auto* owned = new Image(std::move(image));
  py::capsule free_when_done(
      owned, [](void* p) { delete reinterpret_cast<Image*>(p); });
  return py::array_t<float>({owned->rows(), owned->cols()}, owned->data(),
                            free_when_done);
}

Mask MaskFromArray(const py::array& array, const SonarModel& sonar,
                   const std::string& what) {
  CheckShape(array, sonar, what);
  const auto values =
      py::array_t<double, py::array::c_style | py::array::forcecast>(array);
  Mask mask(sonar.rows(), sonar.cols());
  for (py::ssize_t k = 0; k < values.size(); ++k) {
    mask[k] = values.data()[k] != 0.0 ? 1 : 0;
  }
  return mask;
}

py::array_t<uint8_t> ArrayFromMask(const Mask& mask) {
  py::array_t<uint8_t> array({mask.rows(), mask.cols()});
  std::copy(mask.values().begin(), mask.values().end(), array.mutable_data());
  return array;
}

Rigid3d RigidFromMatrix(const py::array_t<double>& matrix,
                        const std::string& what) {
  const auto m =
      py::array_t<double, py::array::c_style | py::array::forcecast>(matrix);
  if (m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4) {
    throw py::value_error(what + ": shape " + ShapeText(m) +
                          " must be (4, 4) (a homogeneous transform)");
  }
  Eigen::Matrix4d t;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) t(i, j) = m.at(i, j);
  }
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  if (!t.allFinite() ||
      (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() >
          1e-6 ||
      r.determinant() < 0.0) {
    throw py::value_error(what +
                          ": the top-left 3 x 3 block must be a rotation");
  }
  return Rigid3d(Eigen::Quaterniond(r).normalized(), t.topRightCorner<3, 1>());
}

py::array_t<double> MatrixFromRigid(const Rigid3d& transform) {
  py::array_t<double> array({4, 4});
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = transform.rotation.toRotationMatrix();
  t.topRightCorner<3, 1>() = transform.translation;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) array.mutable_at(i, j) = t(i, j);
  }
  return array;
}

ElevationProblemData ProblemFromArrays(const FloatArray& target,
                                       const py::sequence& sources,
                                       const py::sequence& source_from_target,
                                       const SonarModel& sonar,
                                       const py::object& mask,
                                       const py::object& motion_prior_sigma) {
  if (sources.size() != source_from_target.size()) {
    throw py::value_error(
        "sources and source_from_target must have the same length");
  }
  ElevationProblemData data;
  data.sonar = &sonar;
  data.target = ImageFromArray(target, sonar, "target");
  if (mask.is_none()) {  // as a sequence without masks/NAME.png
    data.mask = Mask(data.target.rows(), data.target.cols());
    for (size_t k = 0; k < data.target.size(); ++k) {
      data.mask[k] = data.target.data()[k] > kDefaultMaskThreshold ? 1 : 0;
    }
  } else {
    data.mask = MaskFromArray(mask.cast<py::array>(), sonar, "mask");
  }
  for (size_t s = 0; s < sources.size(); ++s) {
    const std::string index = "[" + std::to_string(s) + "]";
    ElevationSource source;
    source.image =
        ImageFromArray(sources[s].cast<FloatArray>(), sonar, "sources" + index);
    source.source_from_target =
        RigidFromMatrix(source_from_target[s].cast<py::array_t<double>>(),
                        "source_from_target" + index);
    data.sources.push_back(std::move(source));
  }
  SetMotionPriorSigma(motion_prior_sigma, &data);
  std::string error;
  if (!data.Check(&error)) throw py::value_error(error);
  return data;
}

py::array_t<double> ArrayFromMotionSigma(
    const Eigen::Matrix<double, 6, 1>& sigma) {
  py::array_t<double> array(6);
  for (int k = 0; k < 6; ++k) array.mutable_at(k) = sigma[k];
  return array;
}

py::dict DictFromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text).cast<py::dict>();
}

}  // namespace python
}  // namespace fls3d
