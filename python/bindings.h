// The pieces shared by the binding files of the Python module (module.cc):
// numpy <-> Image conversions and the registration functions.
#ifndef FLS3D_PYTHON_BINDINGS_H_
#define FLS3D_PYTHON_BINDINGS_H_

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "solver/elevation_problem.h"
#include "solver/image.h"
#include "solver/mask.h"
#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"

namespace fls3d {
namespace python {

namespace py = pybind11;

// C-contiguous float32; pybind11 converts (copies) other dtypes and layouts.
using FloatArray =
    py::array_t<float, py::array::c_style | py::array::forcecast>;

// An H x W array as an Image (one copy: Image owns its pixels). ValueError
// naming `what` unless the array is 2-D with the sonar's rows x cols.
Image ImageFromArray(const FloatArray& array, const SonarModel& sonar,
                     const std::string& what);
// The image as a float32 H x W array that owns it (no copy of the pixels).
py::array_t<float> ArrayFromImage(Image image);
// Non-zero pixels of an H x W array (any numeric dtype), as the solver's mask.
Mask MaskFromArray(const py::array& array, const SonarModel& sonar,
                   const std::string& what);
py::array_t<uint8_t> ArrayFromMask(const Mask& mask);
// A 4 x 4 homogeneous transform <-> Rigid3d; ValueError naming `what` unless
// finite with a rotation block that is a rotation.
Rigid3d RigidFromMatrix(const py::array_t<double>& matrix,
                        const std::string& what);
py::array_t<double> MatrixFromRigid(const Rigid3d& transform);

// The problem of one triplet from numpy arrays (see fls3d.solve).
// `motion_prior_sigma`: None, or per source refine_motion's prior σ (6
// values: ω_x, ω_y, ω_z [rad], t_x, t_y, t_z [m]; zeros = the options'),
// as Sequence.triplet() gives it from frames.csv.
ElevationProblemData ProblemFromArrays(const FloatArray& target,
                                       const py::sequence& sources,
                                       const py::sequence& source_from_target,
                                       const SonarModel& sonar,
                                       const py::object& mask,
                                       const py::object& motion_prior_sigma);
// A source's σ as Sequence.triplet() returns it: float64 (6,).
py::array_t<double> ArrayFromMotionSigma(
    const Eigen::Matrix<double, 6, 1>& sigma);

// json.loads(text), for the reports the CLI writes as JSON.
py::dict DictFromJson(const std::string& text);

void BindSonar(py::module_& m);
void BindSequence(py::module_& m);
void BindOptions(py::module_& m);
void BindSolve(py::module_& m);
void BindDiagnose(py::module_& m);
void BindMotion(py::module_& m);
void BindLabelManifest(py::module_& m);

}  // namespace python
}  // namespace fls3d

#endif  // FLS3D_PYTHON_BINDINGS_H_
