// fls3d filter: scores every triplet of a dataset by how much its data
// constrain elevation (the data-only information of fls3d diagnose, texture
// aware) and writes filter.csv: the paper's future work, "auto-filtering
// degenerate motions from a dataset with various motions".
#include <gflags/gflags.h>

#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "apps/frame_solution.h"
#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_diagnosis.h"
#include "solver/motion_observability.h"

namespace fls3d {
namespace {

constexpr char kName[] = "filter";

// The source motion with the largest aperture displacement: its dominant
// component and image-free verdict.
void DominantMotion(const std::vector<MotionObservability>& motions,
                    std::string* component, std::string* verdict) {
  *component = "none";
  *verdict = "degenerate";
  double best = -1.0;
  for (const MotionObservability& m : motions) {
    if (m.motion.median_px > best) {
      best = m.motion.median_px;
      *component = TwistComponentName(m.dominant_component);
      *verdict = ToString(m.motion.verdict);
    }
  }
}

}  // namespace

int RunFilter(int /*argc*/, char** /*argv*/) {
  DiagnosisOptions options;
  std::string error;
  if (!RequireFlags({"dataset", "output"}, &error) ||
      !DiagnosisOptionsFromFlags(&options, &error)) {
    return ReportError(kName, error);
  }
  options.posterior = false;  // the data information is what scores
  ElevationSolverOptions solver_options;
  solver_options.num_threads = ThreadsFromFlags();
  Sequence sequence;
  std::vector<Triplet> triplets;
  if (!LoadSequence(FLAGS_dataset, &sequence, &error) ||
      !SelectTriplets(sequence, FLAGS_frame, &triplets, &error)) {
    return ReportError(kName, error);
  }
  const SonarModel sonar(sequence.sonar);
  if (!MakeDirectories(FLAGS_output, &error)) return ReportError(kName, error);
  std::ostringstream csv;
  csv << "target,observable_fraction,verdict,dominant_component,"
         "motion_verdict,effective_rank,num_pixels,error\n";
  std::map<std::string, int> counts;
  int failures = 0;
  for (const Triplet& triplet : triplets) {
    TripletData data;
    Image elevation;
    ElevationDiagnosis diagnosis;
    ElevationSolverOptions solved_with;
    PhotometricFit fit;
    if (!LoadTripletData(sequence, triplet, sonar, &data, &error) ||
        !FrameSolution(solver_options, FLAGS_solution, triplet.target, data,
                       &elevation, &solved_with, &fit, &error) ||
        !DiagnoseElevation(options, solved_with, data.problem, elevation,
                           &diagnosis, &error)) {
      ReportFrameError(kName, triplet.target, error);
      // Kept in the table with its error (an RFC 4180 field).
      csv << csv::CsvField(triplet.target) << ",,failed,,,,,"
          << csv::CsvField(error) << "\n";
      ++counts["failed"];
      ++failures;
      continue;
    }
    diagnosis.verdict = VerdictWithFit(diagnosis.verdict, fit);
    std::string component, motion_verdict;
    DominantMotion(AnalyzeSourceMotions(data.problem), &component,
                   &motion_verdict);
    csv << csv::CsvField(triplet.target) << "," << std::setprecision(6)
        << diagnosis.observable_fraction << "," << ToString(diagnosis.verdict)
        << "," << component << "," << motion_verdict << ","
        << diagnosis.effective_rank << "," << diagnosis.num_pixels << ",\n";
    ++counts[ToString(diagnosis.verdict)];
    std::cout << triplet.target << ": " << ToString(diagnosis.verdict)
              << ", observable fraction " << diagnosis.observable_fraction
              << ", dominant motion " << component << " (" << motion_verdict
              << ")" << std::endl;
  }
  const std::string path = JoinPath(FLAGS_output, "filter.csv");
  if (!WriteFileAtomically(path, csv.str(), &error)) {
    return ReportError(kName, error);
  }
  std::cout << "fls3d filter: " << triplets.size() << " triplets:";
  for (const char* verdict :
       {"effective", "weak", "unexplained", "degenerate", "failed"}) {
    std::cout << " " << counts[verdict] << " " << verdict;
  }
  std::cout << " -> " << path << std::endl;
  return FramesExitCode(failures);
}

}  // namespace fls3d
