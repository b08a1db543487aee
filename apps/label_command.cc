// fls3d label: pseudo-labels for training networks, for every triplet of a
// sequence (or a shard of them), in parallel and resumably
// (label/label_run.h); or, with --merge, one manifest over shard outputs
// (label/label_merge.h). The solver's flags are solve's, the diagnosis
// flags diagnose's (apps/flag_options.h).
#include <gflags/gflags.h>

#include <iostream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "label/label_merge.h"
#include "label/label_run.h"
#include "label/openmp_limit.h"

namespace fls3d {
namespace {

constexpr char kName[] = "label";

int RunMerge() {
  if (!FLAGS_dataset.empty() || !FLAGS_shard.empty() || !FLAGS_frame.empty()) {
    return ReportError(kName,
                       "--merge takes only --output (not --dataset, --shard "
                       "or --frame)");
  }
  std::vector<LabelRecord> rows;
  std::string error;
  if (!MergeLabelShards(SplitFlagList(FLAGS_merge), FLAGS_output, &rows,
                        &error)) {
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
  if (!LabelRunOptionsFromFlags(&options, &error)) {
    return ReportError(kName, error);
  }
  if (options.frame.solver.linear_solver ==
      LinearSolver::kSparseNormalCholesky) {
    // Cap CHOLMOD's OpenMP team (label/openmp_limit.h); gflags kept the
    // arguments as they were given ("label", flags...).
    std::vector<std::string> argv = {"fls3d"};
    for (const std::string& arg : gflags::GetArgvs()) argv.push_back(arg);
    RestartWithOpenMpThreadLimit(argv);
  }
  LabelRunSummary summary;
  if (!RunLabelling(options, FLAGS_dataset, FLAGS_output, &summary, &error)) {
    return ReportError(kName, error);
  }
  std::cout << "labelled " << summary.num_labelled << " frames ("
            << summary.num_degenerate << " degenerate, "
            << summary.num_unexplained << " unexplained), "
            << summary.num_failed << " failed, " << summary.num_resumed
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
      ReportFrameError(kName, r.frame, r.error);
    }
  }
  return FramesExitCode(summary.num_failed);
}

}  // namespace fls3d
