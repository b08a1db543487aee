// The objective's two block layouts (solver/elevation_objective.h) side by
// side on rendered scenes, to say whether the per-term blocks still earn
// their place: for every triplet of the given sequence folders, the same
// problem solved with
//   per-pixel L1   per-pixel blocks (warp cache), no SSIM
//   per-term L1    per-term blocks with the plain autodiff functors (no
//                  cache), no SSIM: the same cost as the row above
//   per-pixel      the defaults (constant-elevation SSIM windows)
//   per-term 9p    per-term blocks with 9-parameter SSIM windows
//                  (--ssim_constant_window=false)
// interleaved, `--repeats` times each, printing per layout the median solve
// time, the MAE against the truth and the final cost (the photometric model
// is off in the L1 rows: it needs the cache).
//
//   build/benchmarks/block_layout --datasets SEQ1,SEQ2 [--repeats 3]
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "eval/elevation_error.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"

DEFINE_string(datasets, "", "Comma-separated sequence folders.");
DEFINE_int32(repeats, 3, "Solves per layout and triplet (median time).");
DEFINE_int32(threads, 2, "Solver threads.");

namespace fls3d {
namespace {

double Now() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

struct Layout {
  const char* name;
  ElevationSolverOptions options;
};

std::vector<Layout> Layouts() {
  std::vector<Layout> layouts(4);
  layouts[0].name = "per-pixel L1";
  layouts[0].options.use_ssim = false;
  layouts[0].options.photometric_model = false;
  layouts[1].name = "per-term L1";
  layouts[1].options = layouts[0].options;
  layouts[1].options.use_warp_cache = false;
  layouts[2].name = "per-pixel";
  layouts[3].name = "per-term 9p";
  layouts[3].options.ssim_constant_elevation_window = false;
  for (Layout& layout : layouts) layout.options.num_threads = FLAGS_threads;
  return layouts;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int Run() {
  std::vector<std::string> folders;
  std::stringstream list(FLAGS_datasets);
  for (std::string f; std::getline(list, f, ',');) folders.push_back(f);
  const std::vector<Layout> layouts = Layouts();
  std::printf(
      "| triplet | layout | median s | MAE rad | final cost | "
      "blocks |\n|---|---|---|---|---|---|\n");
  for (const std::string& folder : folders) {
    Sequence sequence;
    std::string error;
    if (!LoadSequence(folder, &sequence, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    const SonarModel sonar(sequence.sonar);
    for (const Triplet& triplet : sequence.triplets) {
      TripletData data;
      if (!LoadTripletData(sequence, triplet, sonar, &data, &error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        return 1;
      }
      std::vector<std::vector<double>> seconds(layouts.size());
      std::vector<SolveSummary> summaries(layouts.size());
      std::vector<double> mae(layouts.size());
      for (int r = 0; r < FLAGS_repeats; ++r) {
        for (size_t k = 0; k < layouts.size(); ++k) {
          ElevationSolution solution;
          const double start = Now();
          if (!SolveElevation(layouts[k].options, data.problem, &solution,
                              &summaries[k], &error)) {
            std::fprintf(stderr, "%s\n", error.c_str());
            return 1;
          }
          seconds[k].push_back(Now() - start);
          mae[k] =
              CompareElevation(solution.elevation_rad, data.truth_elevation_rad)
                  .mae_rad;
        }
      }
      for (size_t k = 0; k < layouts.size(); ++k) {
        std::printf("| %s | %s | %.3f | %.5f | %.4g | %d |\n",
                    triplet.target.c_str(), layouts[k].name, Median(seconds[k]),
                    mae[k], summaries[k].final_cost,
                    summaries[k].num_residual_blocks);
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace fls3d

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return fls3d::Run();
}
