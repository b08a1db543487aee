// fls3d.motion_verdict: the image-free observability of elevation under one
// frame's motion (solver/motion_observability.h, `fls3d motion-field
// --verdict`), with the CLI's flag names: tx, ty, tz [m], wx, wy, wz [deg].
#include "io/motion_verdict.h"
#include "python/bindings.h"
#include "solver/motion_field.h"
#include "solver/motion_observability.h"

namespace fls3d {
namespace python {
namespace {

Twist TwistOfFlags(double tx, double ty, double tz, double wx, double wy,
                   double wz) {
  Twist twist;
  twist.translation_m = Eigen::Vector3d(tx, ty, tz);
  twist.rotation_rad =
      Eigen::Vector3d(DegToRad(wx), DegToRad(wy), DegToRad(wz));
  return twist;
}

py::dict MotionVerdictOf(double tx, double ty, double tz, double wx, double wy,
                         double wz, const py::object& sonar) {
  const SonarModel model =
      sonar.is_none() ? SonarModel(SonarGeometry()) : sonar.cast<SonarModel>();
  const Twist twist = TwistOfFlags(tx, ty, tz, wx, wy, wz);
  const MotionObservabilityOptions options;
  MotionObservability result;
  std::string error;
  if (!AnalyzeMotionObservability(model, twist, options, &result, &error)) {
    throw py::value_error(error);
  }
  return DictFromJson(MotionVerdictJson(model, twist, options, result));
}

}  // namespace

void BindMotion(py::module_& m) {
  m.def("motion_verdict", &MotionVerdictOf, py::kw_only(), py::arg("tx") = 0.0,
        py::arg("ty") = 0.0, py::arg("tz") = 0.0, py::arg("wx") = 0.0,
        py::arg("wy") = 0.0, py::arg("wz") = 0.0, py::arg("sonar") = py::none(),
        R"doc(Can this per-frame motion reveal elevation, whatever the scene?

tx, ty, tz [m] and wx, wy, wz [deg] as `fls3d motion-field --verdict`;
sonar: a SonarModel (default: the built-in ARIS Explorer 3000-like one).
Returns verdict.json's fields as a dict (verdict: degenerate, weak or
effective).)doc");
}

}  // namespace python
}  // namespace fls3d
