// The options of fls3d.solve and fls3d.diagnose: keyword arguments named as
// the CLI's flags (apps/flags.cc: solve's and diagnose's), set
// through the tables below, then checked by the options' own Check(), whose
// message the ValueError carries exactly as the CLI prints it after
// "fls3d solve: error: ". python/tests/solve_test.py checks that every flag
// of `fls3d solve` and `fls3d diagnose` is here.
#include <algorithm>

#include "apps/command.h"
#include "apps/flag_errors.h"
#include "python/options.h"
#include "util/thread_pool.h"

namespace fls3d {
namespace python {

template <>
bool OptionValue<bool>(const std::string& name, const py::handle& value) {
  if (!py::isinstance<py::bool_>(value)) {
    throw py::value_error("illegal value '" + std::string(py::repr(value)) +
                          "' specified for bool flag '" + name + "'");
  }
  return value.cast<bool>();
}
template <>
int OptionValue<int>(const std::string& name, const py::handle& value) {
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value)) {
    throw py::value_error("illegal value '" + std::string(py::repr(value)) +
                          "' specified for int32 flag '" + name + "'");
  }
  return value.cast<int>();
}
template <>
double OptionValue<double>(const std::string& name, const py::handle& value) {
  if (!(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) ||
      py::isinstance<py::bool_>(value)) {
    throw py::value_error("illegal value '" + std::string(py::repr(value)) +
                          "' specified for double flag '" + name + "'");
  }
  return value.cast<double>();
}
template <>
std::string OptionValue<std::string>(const std::string& name,
                                     const py::handle& value) {
  if (!py::isinstance<py::str>(value)) {
    throw py::value_error("illegal value '" + std::string(py::repr(value)) +
                          "' specified for string flag '" + name + "'");
  }
  return value.cast<std::string>();
}

std::vector<std::string> KeywordNames(const py::dict& kwargs) {
  std::vector<std::string> names;
  for (auto item : kwargs) names.push_back(py::str(item.first));
  return names;
}

void RejectUnusedKeywords(const std::string& function,
                          const std::vector<std::string>& unused,
                          const std::vector<std::string>& known) {
  if (unused.empty()) return;
  std::string options;
  for (const std::string& name : known) {
    options += (options.empty() ? "" : ", ") + name;
  }
  throw py::type_error(function + "() got an unexpected keyword argument '" +
                       unused.front() + "' (options: " + options + ")");
}

const OptionTable<ElevationSolverOptions>& SolverOptionTable() {
  using O = ElevationSolverOptions;
  static const auto* table = [] {
    auto* t = new OptionTable<O>;
    t->Member("beta", &O::beta)
        .Member("lambda_r", &O::lambda_r)
        .Member("lambda_s", &O::lambda_s)
        .Member("ssim", &O::use_ssim)
        .Member("ssim_constant_window", &O::ssim_constant_elevation_window)
        .Member("pyramid_levels", &O::pyramid_levels)
        .Member("sweep", &O::use_sweep)
        .Member("refine", &O::use_refinement)
        .Add<int>("sweep_hypotheses",
                  [](O& o) -> int& { return o.sweep.num_hypotheses; })
        .Converted<std::string>(
            "sweep_cost",
            [](O& o, const std::string& name) {
              std::string error;
              if (!SweepCostFromString(name, &o.sweep.cost, &error)) {
                throw py::value_error("flag --" + error);
              }
            },
            [](const O& o) { return std::string(ToString(o.sweep.cost)); })
        .Member("compensation", &O::photometric_compensation)
        .Member("photometric_model", &O::photometric_model)
        .Member("speckle_smoothing_px", &O::speckle_smoothing_px)
        .Member("speckle_min_relative_noise", &O::speckle_min_relative_noise)
        .Member("finer_level_rounds", &O::finer_level_rounds)
        // the motion flags (apps/flags.cc)
        .Member("refine_motion", &O::refine_motion)
        .Converted<double>(
            "motion_prior_rot_deg",
            [](O& o, double deg) {
              o.motion_prior_rotation_rad = DegToRad(deg);
            },
            [](const O& o) { return RadToDeg(o.motion_prior_rotation_rad); })
        .Member("motion_prior_trans_m", &O::motion_prior_translation_m)
        .Member("max_iterations", &O::max_iterations)
        .Member("reweighted_steps", &O::reweighted_steps)
        .Converted<std::string>(
            "linear_solver",
            [](O& o, const std::string& name) {
              std::string error;
              if (!LinearSolverFromString(name, &o.linear_solver, &error)) {
                throw py::value_error("flag --" + error);
              }
            },
            [](const O& o) { return std::string(ToString(o.linear_solver)); })
        // --threads: 0 (the default) = every core; bounded as the CLI.
        .Member("threads", &O::num_threads);
    return t;
  }();
  return *table;
}

const OptionTable<DiagnosisOptions>& DiagnosisOptionTable() {
  using O = DiagnosisOptions;
  static const auto* table = [] {
    auto* t = new OptionTable<O>;
    t->Member("observable_sigma_fraction", &O::observable_sigma_fraction)
        .Member("degenerate_below", &O::degenerate_below)
        .Member("effective_from", &O::effective_from)
        .Member("posterior", &O::posterior)
        .Member("scale_discrepancy", &O::scale_discrepancy)
        .Member("scale_discrepancy_iterations",
                &O::scale_discrepancy_iterations);
    return t;
  }();
  return *table;
}

ElevationSolverOptions DefaultSolverOptions() {
  ElevationSolverOptions options;
  options.num_threads = 0;  // the CLI's --threads default: every core
  return options;
}

void CheckSolverOptions(ElevationSolverOptions* options) {
  // The CLI's bounds of the flags that size allocations first (the same
  // rule and message as `fls3d solve`), then the options' own Check().
  const OptionTable<ElevationSolverOptions>& table = SolverOptionTable();
  for (const FlagBound& bound : FlagBounds()) {
    const auto& names = table.names();
    if (std::find(names.begin(), names.end(), bound.name) == names.end()) {
      continue;
    }
    std::string error;
    if (!CheckFlagBound(bound, table.Text(*options, bound.name), &error)) {
      throw py::value_error(error);
    }
  }
  options->num_threads = ResolveThreadCount(options->num_threads);
  std::string error;
  if (!options->Check(&error)) {
    throw py::value_error(FlagError(
        SolverFieldFlags(), error,
        [&](const char* flag) { return table.Text(*options, flag); }));
  }
}

void CheckDiagnosisOptions(const DiagnosisOptions& options) {
  std::string error;
  if (!options.Check(&error)) {
    throw py::value_error(FlagError(DiagnosisFieldFlags(), error));
  }
}

void BindOptions(py::module_& m) {
  m.def(
      "solve_options",
      [] { return SolverOptionTable().Values(DefaultSolverOptions()); },
      "The keyword options of solve() (the flags of `fls3d solve`) and "
      "their defaults.");
  m.def(
      "diagnose_options",
      [] { return DiagnosisOptionTable().Values(DiagnosisOptions()); },
      "The diagnosis options of diagnose() (the flags of `fls3d diagnose`) "
      "and their defaults.");
}

}  // namespace python
}  // namespace fls3d
