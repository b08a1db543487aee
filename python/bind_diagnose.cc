// fls3d.diagnose: is elevation observable in one frame's problem
// (solver/elevation_diagnosis.h): σ, σ_data and the verdict, with the GIL
// released while the Hessian is built and inverted.
#include "python/options.h"
#include "solver/elevation_diagnosis.h"
#include "solver/elevation_solver.h"
#include "solver/motion_observability.h"
#include "writers/diagnosis_outputs.h"

namespace fls3d {
namespace python {
namespace {

py::dict Diagnose(const FloatArray& target, const py::sequence& sources,
                  const py::sequence& source_from_target,
                  const SonarModel& sonar, const py::object& mask,
                  const py::object& elevation,
                  const py::object& motion_prior_sigma,
                  const py::kwargs& kwargs) {
  ElevationSolverOptions solver_options = DefaultSolverOptions();
  DiagnosisOptions options;
  std::vector<std::string> unused = KeywordNames(kwargs);
  SolverOptionTable().Apply(kwargs, &solver_options, &unused);
  DiagnosisOptionTable().Apply(kwargs, &options, &unused);
  std::vector<std::string> known = DiagnosisOptionTable().names();
  for (const std::string& n : SolverOptionTable().names()) known.push_back(n);
  RejectUnusedKeywords("diagnose", unused, known);
  CheckDiagnosisOptions(options);
  CheckSolverOptions(&solver_options);
  if (solver_options.refine_motion && !elevation.is_none()) {
    throw py::value_error(
        "diagnose: refine_motion solves the frame now; it cannot take "
        "elevation");
  }
  ElevationProblemData data = ProblemFromArrays(
      target, sources, source_from_target, sonar, mask, motion_prior_sigma);
  Image elevation_rad;
  if (!elevation.is_none()) {
    elevation_rad =
        ImageFromArray(elevation.cast<FloatArray>(), sonar, "elevation");
  }
  ElevationDiagnosis diagnosis;
  DiagnosisContext context;
  ElevationSolution solution;
  std::string error;
  bool ok = true;
  {
    py::gil_scoped_release release;
    // As `fls3d diagnose`: the photometric fit's verdict and its σ rule,
    // the solve's own self-check when it solves now; with refine_motion the
    // diagnosis holds the refined motions fixed and reports them.
    PhotometricFit fit;
    ElevationSolverOptions diagnosed_with = solver_options;
    diagnosed_with.refine_motion = false;
    if (elevation_rad.empty()) {  // as `fls3d diagnose` without --solution
      SolveSummary summary;
      ok = SolveElevation(solver_options, data, &solution, &summary, &error);
      elevation_rad = solution.elevation_rad;
      fit = summary.fit;
      if (ok && solver_options.refine_motion) {
        UseRefinedMotions(solution, &data);
        context.refined = &solution;
      }
    } else {
      fit = AssessSolutionFit(solver_options, data, elevation_rad);
    }
    ok = ok && DiagnoseElevation(OptionsForFit(options, fit), diagnosed_with,
                                 data, elevation_rad, &diagnosis, &error);
    if (ok) {
      ApplyPhotometricFit(fit, elevation_rad, data.sonar->max_elevation_rad(),
                          &diagnosis);
      context.motions = AnalyzeSourceMotions(data);
    }
  }
  if (!ok) throw py::value_error(error);
  // The fields of `fls3d diagnose`'s NAME.diagnosis.json, and the maps.
  py::dict result =
      DictFromJson(DiagnosisJson("", options, diagnosis, context));
  result.attr("pop")("frame");
  result["sigma_rad"] = ArrayFromImage(std::move(diagnosis.sigma_rad));
  result["sigma_data_rad"] =
      ArrayFromImage(std::move(diagnosis.sigma_data_rad));
  result["elevation_rad"] = ArrayFromImage(std::move(elevation_rad));
  return result;
}

}  // namespace

void BindDiagnose(py::module_& m) {
  m.def("diagnose", &Diagnose, py::arg("target"), py::arg("sources"),
        py::arg("source_from_target"), py::arg("sonar"), py::kw_only(),
        py::arg("mask") = py::none(), py::arg("elevation") = py::none(),
        py::arg("motion_prior_sigma") = py::none(),
        R"doc(Diagnoses whether one frame's elevation is observable.

The arguments of solve() (with motion_prior_sigma); elevation: the map to
diagnose at (default: solve now, as `fls3d diagnose` without --solution).
Options: the flags of `fls3d diagnose` (diagnose_options()) and of `fls3d
solve`. Returns a dict with the fields of NAME.diagnosis.json (verdict,
degenerate, observable_fraction, ...) and the float32 H x W maps sigma_rad
(posterior sigma), sigma_data_rad (data only, inf = no information) and
elevation_rad.)doc");
}

}  // namespace python
}  // namespace fls3d
