// fls3d.solve: one frame's elevation map (solver/elevation_solver.h) from
// numpy arrays, with the GIL released while Ceres runs.
#include "python/options.h"
#include "solver/elevation_solver.h"
#include "writers/solve_outputs.h"

namespace fls3d {
namespace python {
namespace {

py::tuple Solve(const FloatArray& target, const py::sequence& sources,
                const py::sequence& source_from_target, const SonarModel& sonar,
                const py::object& mask, const py::object& motion_prior_sigma,
                const py::object& truth, const py::kwargs& kwargs) {
  const OptionTable<ElevationSolverOptions>& table = SolverOptionTable();
  ElevationSolverOptions options = DefaultSolverOptions();
  std::vector<std::string> unused = KeywordNames(kwargs);
  table.Apply(kwargs, &options, &unused);
  RejectUnusedKeywords("solve", unused, table.names());
  CheckSolverOptions(&options);
  const ElevationProblemData data = ProblemFromArrays(
      target, sources, source_from_target, sonar, mask, motion_prior_sigma);
  Image truth_rad;
  if (!truth.is_none()) {
    truth_rad = ImageFromArray(truth.cast<FloatArray>(), sonar, "truth");
  }
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  bool ok;
  {
    py::gil_scoped_release release;
    ok = SolveElevation(options, data, &solution, &summary, &error);
  }
  if (!ok) throw py::value_error(error);
  // The same fields as `fls3d solve`'s NAME.report.json: the options solved
  // with, and with a truth its comparison.
  ElevationErrorStats stats;
  if (!truth.is_none()) {
    stats = CompareElevation(solution.elevation_rad, truth_rad);
  }
  const py::dict report = DictFromJson(SolveReportJson(
      "", summary, solution, truth.is_none() ? nullptr : &stats, &options));
  report.attr("pop")("frame");
  return py::make_tuple(ArrayFromImage(std::move(solution.elevation_rad)),
                        report);
}

}  // namespace

void BindSolve(py::module_& m) {
  m.def("solve", &Solve, py::arg("target"), py::arg("sources"),
        py::arg("source_from_target"), py::arg("sonar"), py::kw_only(),
        py::arg("mask") = py::none(),
        py::arg("motion_prior_sigma") = py::none(),
        py::arg("truth") = py::none(),
        R"doc(Solves one frame's elevation map (the paper's Eq. 15-17).

target: float32 H x W intensities in [0, 1]; sources: a list of such
images; source_from_target: a list of 4 x 4 transforms (FORMAT.md:
inverse(world_from_sonar[s]) @ world_from_sonar[t]); sonar: a SonarModel;
mask: H x W, non-zero = solve here (default: target > 0.01, as a sequence
without masks); motion_prior_sigma: per source refine_motion's prior
sigma, 6 values (wx, wy, wz [rad], tx, ty, tz [m]; zeros = the options'),
as triplet()'s "motion_prior_sigma" holds frames.csv's (default: the
options' for every source); truth: float32 H x W true elevations [rad],
NaN where unknown, as triplet()'s "truth_elevation_rad" (the report then
holds "ground_truth", as the command's does with a sequence's truth).
Options are the flags of `fls3d solve` as
keywords (see solve_options()); a bad value raises ValueError with the
CLI's message.
Returns (elevation_rad float32 H x W with NaN where unsolved, report dict
with the fields of NAME.report.json).)doc");
}

}  // namespace python
}  // namespace fls3d
