// fls3d.motion_field: Eq. 9 and Eq. 10 over an azimuth sweep
// (solver/motion_field_sweep.h, `fls3d motion-field`); fls3d.motion_verdict:
// the image-free observability of elevation under one frame's motion
// (solver/motion_observability.h, `fls3d motion-field --verdict`). Both with
// the CLI's flag names: tx, ty, tz [m], wx, wy, wz [deg].
#include <algorithm>

#include "python/bindings.h"
#include "solver/motion_field.h"
#include "solver/motion_field_sweep.h"
#include "solver/motion_observability.h"
#include "writers/motion_verdict.h"

namespace fls3d {
namespace python {
namespace {

// The motion checked with the CLI's words (ValueError on a bad value).
Twist TwistOfFlags(double tx, double ty, double tz, double wx, double wy,
                   double wz) {
  MotionFlags motion;
  motion.tx = tx;
  motion.ty = ty;
  motion.tz = tz;
  motion.wx_deg = wx;
  motion.wy_deg = wy;
  motion.wz_deg = wz;
  std::string error;
  if (!motion.Check(&error)) throw py::value_error(error);
  return motion.ToTwist();
}

py::array_t<double> ArrayOf(const std::vector<double>& values) {
  py::array_t<double> array(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

py::dict MotionFieldOf(double range_m, double elevation_deg,
                       double azimuth_min_deg, double azimuth_max_deg,
                       double azimuth_step_deg, double tx, double ty, double tz,
                       double wx, double wy, double wz) {
  const Twist twist = TwistOfFlags(tx, ty, tz, wx, wy, wz);
  MotionFieldSweepOptions sweep;
  sweep.range_m = range_m;
  sweep.elevation_deg = elevation_deg;
  sweep.azimuth_min_deg = azimuth_min_deg;
  sweep.azimuth_max_deg = azimuth_max_deg;
  sweep.azimuth_step_deg = azimuth_step_deg;
  std::string error;
  if (!sweep.Check(&error)) throw py::value_error(error);
  std::vector<double> columns[5];
  for (const MotionFieldSample& sample : MotionFieldSweep(sweep, twist)) {
    columns[0].push_back(sample.azimuth_deg);
    columns[1].push_back(sample.exact_m.x());
    columns[2].push_back(sample.exact_m.y());
    columns[3].push_back(sample.approx_m.x());
    columns[4].push_back(sample.approx_m.y());
  }
  // The columns of the CLI's motion_field.csv.
  py::dict result;
  const char* names[5] = {"theta_deg", "dx_exact_m", "dy_exact_m",
                          "dx_approx_m", "dy_approx_m"};
  for (int c = 0; c < 5; ++c) result[names[c]] = ArrayOf(columns[c]);
  return result;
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
  const MotionFieldSweepOptions sweep;
  m.def("motion_field", &MotionFieldOf, py::kw_only(),
        py::arg("range_m") = sweep.range_m,
        py::arg("elevation_deg") = sweep.elevation_deg,
        py::arg("azimuth_min_deg") = sweep.azimuth_min_deg,
        py::arg("azimuth_max_deg") = sweep.azimuth_max_deg,
        py::arg("azimuth_step_deg") = sweep.azimuth_step_deg,
        py::arg("tx") = 0.0, py::arg("ty") = 0.0, py::arg("tz") = 0.0,
        py::arg("wx") = 0.0, py::arg("wy") = 0.0, py::arg("wz") = 0.0,
        R"doc(The motion field of one pixel over an azimuth sweep (Fig. 4).

Keywords as `fls3d motion-field`: range_m, elevation_deg, azimuth_min_deg,
azimuth_max_deg, azimuth_step_deg; tx, ty, tz [m] and wx, wy, wz [deg].
Returns a dict of float64 arrays with motion_field.csv's columns:
theta_deg, dx_exact_m, dy_exact_m (Eq. 9), dx_approx_m, dy_approx_m
(Eq. 10), in metres per frame.)doc");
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
