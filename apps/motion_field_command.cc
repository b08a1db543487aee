// fls3d motion-field: the sonar motion field of Eq. 9 (exact) and Eq. 10
// (approximate) over an azimuth sweep, for one range, elevation and motion,
// with the resolutions ρ and γ that decide whether a displacement shows.
// With --verdict: the image-free observability of elevation under the motion
// over the whole fan and aperture (solver/motion_observability.h), a verdict
// degenerate / weak / effective, verdict.json and a sensitivity heat map.
#include <gflags/gflags.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "io/atomic_file.h"
#include "io/pictures.h"
#include "io/sonar_json.h"
#include "solver/motion_field.h"
#include "solver/motion_field_sweep.h"
#include "solver/motion_observability.h"
#include "solver/sonar_model.h"
#include "writers/motion_verdict.h"

namespace fls3d {
namespace {

constexpr char kName[] = "motion-field";

// --verdict: analyze, print the verdict and the summary, write the files.
int RunVerdict(const SonarModel& sonar, const Twist& twist) {
  const MotionObservabilityOptions options;
  MotionObservability result;
  std::string error;
  if (!AnalyzeMotionObservability(sonar, twist, options, &result, &error)) {
    return ReportError(kName, error);
  }
  if (!FLAGS_output.empty()) {
    if (!WriteMotionVerdict(FLAGS_output, sonar, twist, options, result,
                            &error)) {
      return ReportError(kName, error);
    }
    std::cerr << "fls3d motion-field: wrote "
              << JoinPath(FLAGS_output, "verdict.json") << " and "
              << JoinPath(FLAGS_output, "motion_sensitivity.png") << "\n";
  }
  std::cout << MotionVerdictReport(options, result);
  return 0;
}

}  // namespace

int RunMotionField(int /*argc*/, char** /*argv*/) {
  std::string error;
  MotionFlags motion;
  MotionFieldSweepOptions sweep;
  if (!MotionFieldFromFlags(&motion, &sweep, &error)) {
    return ReportError(kName, error);
  }
  SonarGeometry geometry;
  if (!FLAGS_sonar.empty() && !ReadSonarJson(FLAGS_sonar, &geometry, &error)) {
    return ReportError(kName, error);
  }
  const SonarModel sonar(geometry);
  if (!FLAGS_output.empty() && !MakeDirectories(FLAGS_output, &error)) {
    return ReportError(kName, error);
  }

  const Twist twist = motion.ToTwist();
  if (FLAGS_verdict) return RunVerdict(sonar, twist);
  const double r = FLAGS_range_m;
  const double rho = sonar.range_resolution_m();
  const double gamma = r * sonar.mean_beam_spacing_rad();

  std::ostringstream csv;
  csv << std::setprecision(9);
  csv << "# motion field (paper Eq. 9 exact, Eq. 10 approximate) at r = " << r
      << " m, phi = " << FLAGS_elevation_deg << " deg; t = (" << FLAGS_tx
      << ", " << FLAGS_ty << ", " << FLAGS_tz << ") m, w = (" << FLAGS_wx
      << ", " << FLAGS_wy << ", " << FLAGS_wz << ") deg\n"
      << "# range resolution rho = " << rho
      << " m; tangential resolution gamma = r * dtheta = " << gamma << " m\n"
      << "theta_deg,dx_exact_m,dy_exact_m,dx_approx_m,dy_approx_m\n";
  PlotSeries dx_exact{"dx/dt Eq. 9", {}, {}, false};
  PlotSeries dy_exact{"dy/dt Eq. 9", {}, {}, false};
  PlotSeries dx_approx{"dx/dt Eq. 10", {}, {}, true};
  PlotSeries dy_approx{"dy/dt Eq. 10", {}, {}, true};
  for (const MotionFieldSample& sample : MotionFieldSweep(sweep, twist)) {
    const Eigen::Vector2d& exact = sample.exact_m;
    const Eigen::Vector2d& approx = sample.approx_m;
    csv << sample.azimuth_deg << "," << exact.x() << "," << exact.y() << ","
        << approx.x() << "," << approx.y() << "\n";
    for (PlotSeries* s : {&dx_exact, &dy_exact, &dx_approx, &dy_approx}) {
      s->x.push_back(sample.azimuth_deg);
    }
    dx_exact.y.push_back(exact.x());
    dy_exact.y.push_back(exact.y());
    dx_approx.y.push_back(approx.x());
    dy_approx.y.push_back(approx.y());
  }

  if (!FLAGS_output.empty()) {
    const std::string csv_path = JoinPath(FLAGS_output, "motion_field.csv");
    const std::string png_path = JoinPath(FLAGS_output, "motion_field.png");
    std::ostringstream title;
    title << "Motion field, r = " << r << " m, phi = " << FLAGS_elevation_deg
          << " deg";
    const Picture plot =
        LinePlot(title.str(), "azimuth theta [deg]", "displacement [m]",
                 {dx_exact, dy_exact, dx_approx, dy_approx},
                 {{"+rho (range res.)", rho},
                  {"-rho", -rho},
                  {"+gamma (tangential)", gamma},
                  {"-gamma", -gamma}});
    AtomicFileGroup group;  // the CSV and its plot, or neither
    if (!WriteFileAtomically(csv_path, csv.str(), &error) ||
        !WritePicture(png_path, plot, &error) || !group.Commit(&error)) {
      return ReportError(kName, error);
    }
    std::cerr << "fls3d motion-field: wrote " << csv_path << " and " << png_path
              << "\n";
  }
  std::cout << csv.str();
  return 0;
}

}  // namespace fls3d
