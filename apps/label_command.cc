// fls3d label: pseudo-labels for training networks, for every triplet of a
// sequence (or a shard of them), in parallel and resumably
// (label/label_run.h); or, with --merge, one manifest over shard outputs
// (label/label_merge.h). The solver's flags are solve's (solver_flags.h),
// the diagnosis flags diagnose's.
#include <gflags/gflags.h>
#include <unistd.h>

#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/solver_flags.h"
#include "label/label_merge.h"
#include "label/label_run.h"
#include "label/openmp_limit.h"

DEFINE_string(shard, "",
              "Label only shard i/N of the triplets (those whose index in the "
              "sequence's triplet list is i modulo N; e.g. 0/4); empty = all.");
DEFINE_string(merge, "",
              "Comma-separated output folders of shard runs: write one "
              "manifest.csv over them into --output instead of labelling.");
DEFINE_double(progress_interval_s, 10.0,
              "Seconds between progress lines when stderr is not a terminal.");
// --dataset, --frame, --output and --threads (workers; 0 = one per core) are
// common flags (apps/common_flags.cc).

DECLARE_string(solution);
DECLARE_bool(posterior);

namespace fls3d {

// The diagnosis flags (--observable_sigma_fraction, --degenerate_below,
// --effective_from), defined in diagnose_command.cc.
DiagnosisOptions DiagnosisOptionsFromFlags();

namespace {

constexpr char kName[] = "label";

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream s(list);
  std::string item;
  while (std::getline(s, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

int RunMerge() {
  if (!FLAGS_dataset.empty() || !FLAGS_shard.empty() || !FLAGS_frame.empty()) {
    return ReportError(kName,
                       "--merge takes only --output (not --dataset, --shard "
                       "or --frame)");
  }
  std::vector<LabelRecord> rows;
  std::string error;
  if (!MergeLabelShards(SplitList(FLAGS_merge), FLAGS_output, &rows, &error)) {
    return ReportError(kName, error);
  }
  int failed = 0;
  for (const LabelRecord& r : rows) failed += r.status == kLabelFailed;
  std::cout << "merged " << rows.size() << " frames (" << failed
            << " failed) into " << FLAGS_output << "/manifest.csv" << std::endl;
  return failed == 0 ? 0 : 1;
}

}  // namespace

int RunLabel(int /*argc*/, char** /*argv*/) {
  if (FLAGS_output.empty()) return ReportError(kName, "--output is required");
  if (!FLAGS_merge.empty()) return RunMerge();
  if (FLAGS_dataset.empty()) return ReportError(kName, "--dataset is required");
  LabelRunOptions options;
  std::string error;
  if (!SolverOptionsFromFlags(&options.frame.solver, &error)) {
    return ReportError(kName, "flag --" + error);
  }
  options.frame.diagnosis = DiagnosisOptionsFromFlags();
  if (options.frame.solver.linear_solver ==
      LinearSolver::kSparseNormalCholesky) {
    // Cap CHOLMOD's OpenMP team (label/openmp_limit.h); gflags kept the
    // arguments as they were given ("label", flags...).
    std::vector<std::string> argv = {"fls3d"};
    for (const std::string& arg : gflags::GetArgvs()) argv.push_back(arg);
    RestartWithOpenMpThreadLimit(argv);
  }
  options.frame_name = FLAGS_frame;
  if (FLAGS_threads < 0) {
    return ReportError(kName,
                       "flag --threads = " + std::to_string(FLAGS_threads) +
                           " must be >= 0 (0 = one worker per core)");
  }
  options.num_workers = FLAGS_threads;
  if (!ParseShard(FLAGS_shard, &options.shard, &error)) {
    return ReportError(kName, "flag --shard = " + error);
  }
  options.progress = &std::cerr;
  options.progress_terminal = ::isatty(STDERR_FILENO) == 1;
  options.progress_interval_s = FLAGS_progress_interval_s;
  if (!options.frame.solver.Check(&error) ||
      !options.frame.diagnosis.Check(&error)) {
    return ReportError(kName, "flag --" + error);
  }
  if (!FLAGS_solution.empty() || !FLAGS_posterior) {
    return ReportError(kName,
                       "flags --solution and --posterior do not apply to "
                       "label (it solves every frame and needs the posterior "
                       "sigma)");
  }
  if (!(FLAGS_progress_interval_s > 0.0)) {
    return ReportError(kName, "flag --progress_interval_s = " +
                                  std::to_string(FLAGS_progress_interval_s) +
                                  " must be > 0");
  }
  LabelRunSummary summary;
  if (!RunLabelling(options, FLAGS_dataset, FLAGS_output, &summary, &error)) {
    return ReportError(kName, error);
  }
  std::cout << "labelled " << summary.num_labelled << " frames ("
            << summary.num_degenerate << " degenerate), " << summary.num_failed
            << " failed, " << summary.num_resumed
            << " finished by an earlier run; manifest " << FLAGS_output
            << "/manifest.csv" << std::endl;
  if (summary.num_changed > 0) {
    std::cerr << "fls3d label: " << summary.num_changed
              << " frames recorded by an earlier run were labelled again: "
                 "their images, poses, sonar.json or options changed"
              << std::endl;
  }
  for (const LabelRecord& r : summary.records) {
    if (r.status == kLabelFailed) {
      std::cerr << "fls3d label: frame " << r.frame << " failed: " << r.error
                << std::endl;
    }
  }
  return summary.num_failed == 0 ? 0 : 1;
}

}  // namespace fls3d
