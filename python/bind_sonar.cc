// fls3d.SonarModel: the sensor geometry of sonar.json and the projection of
// the paper's Eq. 3-5 (solver/sonar_model.h), vectorized over numpy arrays.
#include <pybind11/stl.h>

#include "io/sonar_json.h"
#include "python/bindings.h"

namespace fls3d {
namespace python {
namespace {

// From sonar.json, or from keyword arguments holding sonar.json's fields
// (same names, same checks and messages).
SonarModel MakeSonar(const py::object& sonar_json, const py::kwargs& fields) {
  SonarGeometry geometry;
  std::string error;
  if (!sonar_json.is_none()) {
    if (fields.size() > 0) {
      throw py::type_error(
          "SonarModel: give a sonar.json path or keyword fields, not both");
    }
    if (!ReadSonarJson(py::str(sonar_json), &geometry, &error)) {
      throw py::value_error(error);
    }
  } else {
    const std::string text =
        py::str(py::module_::import("json").attr("dumps")(fields));
    if (!ParseSonarJson(text, "SonarModel()", &geometry, &error)) {
      throw py::value_error(error);
    }
  }
  return SonarModel(geometry);
}

// (row, col) [continuous pixels] of N x 3 sonar-frame points (Eq. 4-5), and
// whether each lies in the fan and the aperture.
py::tuple Project(const SonarModel& sonar, const py::array_t<double>& points) {
  const auto p = points.unchecked<2>();
  if (p.ndim() != 2 || p.shape(1) != 3) {
    throw py::value_error("points: shape must be (N, 3)");
  }
  py::array_t<double> pixels({p.shape(0), py::ssize_t(2)});
  py::array_t<bool> visible(p.shape(0));
  auto out = pixels.mutable_unchecked<2>();
  auto in_view = visible.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < p.shape(0); ++k) {
    double range, azimuth, elevation;
    PolarFromPoint(Eigen::Vector3d(p(k, 0), p(k, 1), p(k, 2)), &range, &azimuth,
                   &elevation);
    out(k, 0) = sonar.RowOfRange(range);
    out(k, 1) = sonar.ColOfAzimuth(azimuth);
    in_view(k) =
        sonar.InImage(out(k, 0), out(k, 1)) && sonar.InAperture(elevation);
  }
  return py::make_tuple(pixels, visible);
}

// N x 3 sonar-frame points of N (row, col) pixels at N elevations [rad]
// (Eq. 3, the inverse projection given φ).
py::array_t<double> Unproject(const SonarModel& sonar,
                              const py::array_t<double>& pixels,
                              const py::array_t<double>& elevation_rad) {
  const auto px = pixels.unchecked<2>();
  const auto phi = elevation_rad.unchecked<1>();
  if (px.shape(1) != 2 || phi.shape(0) != px.shape(0)) {
    throw py::value_error(
        "pixels: shape must be (N, 2) with elevation_rad of shape (N,)");
  }
  py::array_t<double> points({px.shape(0), py::ssize_t(3)});
  auto out = points.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < px.shape(0); ++k) {
    const Eigen::Vector3d p = PointFromPolar(
        sonar.RangeOfRow(px(k, 0)), sonar.AzimuthOfCol(px(k, 1)), phi(k));
    for (int d = 0; d < 3; ++d) out(k, d) = p(d);
  }
  return points;
}

// The pixel centres: range [m] of each row, azimuth [rad] of each column.
py::tuple PixelCentres(const SonarModel& sonar) {
  py::array_t<double> ranges(sonar.rows()), azimuths(sonar.cols());
  for (int i = 0; i < sonar.rows(); ++i) {
    ranges.mutable_at(i) = sonar.RangeOfRow(double(i));
  }
  for (int j = 0; j < sonar.cols(); ++j) {
    azimuths.mutable_at(j) = sonar.beam_azimuths_rad()[j];
  }
  return py::make_tuple(ranges, azimuths);
}

}  // namespace

void BindSonar(py::module_& m) {
  py::class_<SonarModel>(m, "SonarModel",
                         "A forward-looking sonar's geometry (sonar.json) "
                         "and its projection (the paper's Eq. 3-5).")
      .def(py::init(&MakeSonar), py::arg("sonar_json") = py::none(),
           "SonarModel('SEQ/sonar.json') or SonarModel(range_min_m=..., "
           "range_max_m=..., num_range_bins=..., num_beams=..., "
           "azimuth_fov_deg=..., elevation_aperture_deg=..., "
           "[beam_angles_deg=[...]]): sonar.json's fields and checks.")
      .def_property_readonly("rows", &SonarModel::rows)
      .def_property_readonly("cols", &SonarModel::cols)
      .def_property_readonly("shape",
                             [](const SonarModel& s) {
                               return py::make_tuple(s.rows(), s.cols());
                             })
      .def_property_readonly("range_resolution_m",
                             &SonarModel::range_resolution_m)
      .def_property_readonly("max_elevation_rad",
                             &SonarModel::max_elevation_rad)
      .def_property_readonly(
          "geometry",
          [](const SonarModel& s) {
            return DictFromJson(SonarJsonText(s.geometry()));
          },
          "sonar.json's fields as a dict.")
      .def("project", &Project, py::arg("points"),
           "(pixels (N, 2) of continuous (row, col), visible (N,) bool) of "
           "sonar-frame points (N, 3) [m].")
      .def("unproject", &Unproject, py::arg("pixels"), py::arg("elevation_rad"),
           "Sonar-frame points (N, 3) [m] of pixels (N, 2) at elevations "
           "(N,) [rad].")
      .def("pixel_centres", &PixelCentres,
           "(range_m of each row (H,), azimuth_rad of each column (W,)).")
      .def("__repr__", [](const SonarModel& s) {
        return "SonarModel(" + std::to_string(s.rows()) + " x " +
               std::to_string(s.cols()) + ")";
      });
}

}  // namespace python
}  // namespace fls3d
