// Reproduces the shape of the paper's Table II (simulation, self-supervised
// rows): for each basic motion of Table I it simulates the motion's test
// split (datasets/recipes/<motion>.json), solves every triplet with the
// default ElevationSolverOptions, evaluates the solutions against ground
// truth (eval/frame_metrics.h) and prints one Markdown row per motion with
// the mean MAE, chamfer distance and f-scores beside the paper's figures,
// then the wall time. The point-cloud metrics use the simulator's dense
// sensed surface (surface/NAME.ply), as the paper's "entire sensible
// region"; the f-score against the pixel grid is printed beside it for
// contrast. The paper's supervised rows (EAE, A2FNet) are printed as they
// are: we train no network here.
//
//   build/benchmarks/table2                      # 3 triplets per motion
//   build/benchmarks/table2 --triplets 20        # the recipes' test size
//   build/benchmarks/table2 --table1             # Table I: 1,500 per motion
//   build/benchmarks/table2 --output out/table2  # keep sequences, maps, evals
//
// A plain program rather than a Google Benchmark: it times one long run of
// the whole pipeline, and its result is a table, not a per-iteration figure.
// It calls the same library functions as `fls3d simulate`, `solve` and
// `eval`, in one process, so nothing but the simulated sequences touches the
// disk.
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>

#include "datasets/dataset_generator.h"
#include "datasets/recipe.h"
#include "eval/frame_metrics.h"
#include "io/atomic_file.h"
#include "io/npy_file.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"
#include "writers/eval_outputs.h"

DEFINE_int32(triplets, 3, "Test triplets per motion (ignored with --table1).");
DEFINE_bool(table1, false,
            "Table I size: the recipes' table1_triplets (1,500 per motion).");
DEFINE_int32(rows, 0, "Range bins of the simulated sonar; 0 = the recipe's.");
DEFINE_int32(cols, 0, "Beams of the simulated sonar; 0 = the recipe's.");
DEFINE_string(motions, "tx,ty,tz,wx,wy,wz", "Comma-separated recipe names.");
DEFINE_int32(threads, 0, "Threads for simulator and solver; 0 = all cores.");
DEFINE_string(output, "",
              "Keep everything here: MOTION/sequence, MOTION/predictions "
              "(NAME.elevation.npy), MOTION/eval (fls3d eval's files) and "
              "table2.md; empty = a temporary folder, removed at the end.");
DEFINE_bool(previous_default, false,
            "Solve with the solver's previous defaults (no photometric "
            "model, issue 14) instead of today's, to compare.");
DEFINE_string(sweep_cost, "",
              "The sweep's cost, 'l1' or 'zncc' (empty = the default of the "
              "chosen solver options), to compare.");
DEFINE_string(beam_pattern, "",
              "The photometric model's vertical beam-pattern term, 'on' or "
              "'off' (empty = the chosen solver options' default), to "
              "compare.");
DEFINE_int32(finer_level_rounds, 0,
             "The refinement's rounds at the finer pyramid level "
             "(ElevationSolverOptions::finer_level_rounds; 0 = the chosen "
             "solver options' default), to compare.");
DEFINE_string(recipes, FLS3D_SOURCE_DIR "/datasets/recipes",
              "Folder of the motion recipes.");

namespace fls3d {
namespace {

// Table II: MAE [rad] (NaN: not reported), CD, f-score < 1 mm and < 3 mm
// [%]. First the supervised rows, which we only print, then the
// self-supervised rows of the six motions, which we reproduce.
struct PaperRow {
  const char* motion;
  const char* label;
  double mae, cd, f1, f3;
};
constexpr PaperRow kSupervised[] = {
    {"eae", "EAE (supervised)", 0.0234, 1.210, 72.71, 90.61},
    {"a2fnet", "A2FNet (supervised)", std::numeric_limits<double>::quiet_NaN(),
     1.784, 63.52, 84.77},
};
constexpr PaperRow kPaper[] = {
    {"tx", "t_x", 0.0956, 161.300, 0.06, 0.18},
    {"ty", "t_y", 0.1086, 191.566, 0.02, 0.08},
    {"tz", "t_z", 0.0361, 3.437, 50.29, 73.95},
    {"wx", "ω_x", 0.0298, 1.972, 59.81, 83.26},
    {"wy", "ω_y", 0.1086, 164.500, 0.00, 0.00},
    {"wz", "ω_z", 0.0981, 176.321, 0.00, 0.00},
};

double Now() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      return line.substr(line.find(':') + 2);
    }
  }
  return "unknown CPU";
}

std::string Fixed(double v, int digits) {
  if (std::isnan(v)) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

struct MotionResult {
  const PaperRow* paper;
  std::vector<FrameMetrics> frames;       // against the sensed surface
  std::vector<FrameMetrics> grid_frames;  // against the pixel grid
  int failures = 0;                       // triplets the solver refused
  int rows = 0, cols = 0;
  double simulate_s = 0.0, solve_s = 0.0, eval_s = 0.0;
};

double Mean(const std::vector<MetricAggregate>& aggregate,
            const std::string& name) {
  for (const MetricAggregate& a : aggregate) {
    if (a.name == name) return a.mean;
  }
  LOG(FATAL) << "no metric " << name;
  return 0.0;
}

bool RunMotion(const PaperRow& paper, const std::string& folder,
               int num_threads, MotionResult* result, std::string* error) {
  result->paper = &paper;
  Recipe recipe;
  if (!ReadRecipe(FLAGS_recipes + "/" + paper.motion + ".json", &recipe,
                  error)) {
    return false;
  }
  if (FLAGS_rows > 0) recipe.sonar.num_range_bins = FLAGS_rows;
  if (FLAGS_cols > 0) recipe.sonar.num_beams = FLAGS_cols;
  GenerateOptions generate;
  generate.split = "test";
  generate.table1_size = FLAGS_table1;
  generate.triplets = FLAGS_table1 ? 0 : FLAGS_triplets;
  generate.num_threads = num_threads;
  GenerateSummary generated;
  double t0 = Now();
  const std::string sequence_folder = JoinPath(folder, "sequence");
  if (!GenerateSequence(recipe, generate, sequence_folder, &generated, error)) {
    return false;
  }
  result->simulate_s = Now() - t0;

  Sequence sequence;
  if (!LoadSequence(sequence_folder, &sequence, error)) return false;
  const SonarModel sonar(sequence.sonar);
  result->rows = sonar.rows();
  result->cols = sonar.cols();
  ElevationSolverOptions options = FLAGS_previous_default
                                       ? PreviousSolverDefaults()
                                       : ElevationSolverOptions();
  options.num_threads = num_threads;
  if (!FLAGS_sweep_cost.empty() &&
      !SweepCostFromString(FLAGS_sweep_cost, &options.sweep.cost, error)) {
    return false;
  }
  if (!FLAGS_beam_pattern.empty()) {
    if (FLAGS_beam_pattern != "on" && FLAGS_beam_pattern != "off") {
      *error = "--beam_pattern: '" + FLAGS_beam_pattern +
               "' is neither 'on' nor 'off'";
      return false;
    }
    options.gain_field.beam_pattern = FLAGS_beam_pattern == "on";
  }
  if (FLAGS_finer_level_rounds != 0) {
    options.finer_level_rounds = FLAGS_finer_level_rounds;
  }
  if (!options.Check(error)) return false;
  const std::string predictions = JoinPath(folder, "predictions");
  if (!MakeDirectories(predictions, error)) return false;
  for (const Triplet& triplet : sequence.triplets) {
    TripletData data;
    if (!LoadTripletData(sequence, triplet, sonar, &data, error)) return false;
    ElevationSolution solution;
    SolveSummary summary;
    t0 = Now();
    const bool solved =
        SolveElevation(options, data.problem, &solution, &summary, error);
    result->solve_s += Now() - t0;
    if (!solved) {
      // Scored as an empty prediction (MAE undefined, f-score 0).
      std::cerr << "table2: " << paper.motion << " " << triplet.target
                << ": solver refused: " << *error << std::endl;
      ++result->failures;
      solution.elevation_rad = Image(sonar.rows(), sonar.cols(), std::nanf(""));
    }
    if (!WriteNpyFloat32(
            JoinPath(predictions, triplet.target + ".elevation.npy"),
            solution.elevation_rad, error)) {
      return false;
    }
    SurfacePolylines surface;
    bool has_surface = false;
    if (!LoadGroundTruthSurface(sequence, triplet.target, &surface,
                                &has_surface, error)) {
      return false;
    }
    if (!has_surface) {
      *error = sequence.SurfacePath(triplet.target) + ": missing";
      return false;
    }
    t0 = Now();
    FrameMetrics metrics, grid;
    if (!EvaluateFrame(sonar, triplet.target, solution.elevation_rad,
                       data.truth_elevation_rad, &surface, EvalOptions(),
                       &metrics, error) ||
        !EvaluateFrame(sonar, triplet.target, solution.elevation_rad,
                       data.truth_elevation_rad, EvalOptions(), &grid, error)) {
      return false;
    }
    result->eval_s += Now() - t0;
    result->frames.push_back(metrics);
    result->grid_frames.push_back(grid);
  }
  const std::string eval_folder = JoinPath(folder, "eval");
  return MakeDirectories(eval_folder, error) &&
         WriteEvalOutputs(eval_folder, {sequence_folder, predictions},
                          EvalOptions(), result->frames, error);
}

std::string PaperOnlyRow(const PaperRow& p) {
  return "| " + std::string(p.label) + " | – | " + Fixed(p.mae, 4) + " | – | " +
         Fixed(p.cd, 3) + " | – | " + Fixed(p.f1, 2) + " | – | " +
         Fixed(p.f3, 2) + " | – | – | – | – |\n";
}

std::string Table(const std::vector<MotionResult>& results, double wall_s,
                  int num_threads) {
  std::ostringstream md;
  md << "| motion | MAE [rad] | paper | CD | paper | f-score < 1 mm [%] "
        "| paper | f-score < 3 mm [%] | paper | P / R < 3 mm [%] "
        "| grid f-score < 3 mm [%] | triplets | solve [s/triplet] "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const PaperRow& p : kSupervised) md << PaperOnlyRow(p);
  double simulate = 0, solve = 0, eval = 0;
  int triplets = 0;
  for (const MotionResult& r : results) {
    const std::vector<MetricAggregate> a = AggregateMetrics(r.frames);
    const std::vector<MetricAggregate> grid = AggregateMetrics(r.grid_frames);
    const PaperRow& p = *r.paper;
    const int n = static_cast<int>(r.frames.size());
    md << "| " << p.label << " | " << Fixed(Mean(a, "mae_rad"), 4) << " | "
       << Fixed(p.mae, 4) << " | " << Fixed(Mean(a, "chamfer"), 3) << " | "
       << Fixed(p.cd, 3) << " | " << Fixed(100 * Mean(a, "fscore_1mm"), 2)
       << " | " << Fixed(p.f1, 2) << " | "
       << Fixed(100 * Mean(a, "fscore_3mm"), 2) << " | " << Fixed(p.f3, 2)
       << " | " << Fixed(100 * Mean(a, "precision_3mm"), 1) << " / "
       << Fixed(100 * Mean(a, "recall_3mm"), 1) << " | "
       << Fixed(100 * Mean(grid, "fscore_3mm"), 2) << " | " << n;
    if (r.failures > 0) md << " (" << r.failures << " refused)";
    md << " | " << Fixed(r.solve_s / std::max(n, 1), 2) << " |\n";
    simulate += r.simulate_s;
    solve += r.solve_s;
    eval += r.eval_s;
    triplets += n;
  }
  const MotionResult& any = results.front();
  md << "\nOurs: mean over the test triplets of each motion, " << any.rows
     << "x" << any.cols
     << " images, `fls3d solve` defaults (no learning); paper: "
        "self-supervised EAE-Net trained on that motion (the first two rows: "
        "the paper's supervised networks, not reproduced). MAE in radians "
        "(the paper's β = 1000 scaling not applied). CD = Eq. 19 with ν = "
        "500 on distances in metres (so m²; the paper labels its column "
        "\"[m]\"). Point-cloud metrics against the dense sensed surface "
        "(surface/NAME.ply sampled every 0.2 mm); P / R: precision and "
        "recall of the 3 mm f-score; grid: the same f-score against the "
        "ground-truth map's pixel grid instead.\n\nWall time "
     << Fixed(wall_s, 1) << " s for " << triplets << " triplets: simulate "
     << Fixed(simulate, 1) << " s, solve " << Fixed(solve, 1) << " s, evaluate "
     << Fixed(eval, 2) << " s; " << num_threads << " threads on "
     << std::thread::hardware_concurrency() << " cores (" << CpuModel()
     << ").\n";
  return md.str();
}

int Run() {
  const double start = Now();
  const int num_threads =
      FLAGS_threads > 0
          ? FLAGS_threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (FLAGS_triplets < 1 && !FLAGS_table1) {
    std::cerr << "table2: error: --triplets = " << FLAGS_triplets
              << " must be >= 1" << std::endl;
    return 2;
  }
  std::vector<const PaperRow*> rows;
  std::stringstream list(FLAGS_motions);
  for (std::string name; std::getline(list, name, ',');) {
    const PaperRow* found = nullptr;
    for (const PaperRow& p : kPaper) {
      if (name == p.motion) found = &p;
    }
    if (found == nullptr) {
      std::cerr << "table2: error: --motions: unknown motion '" << name
                << "' (tx, ty, tz, wx, wy, wz)" << std::endl;
      return 2;
    }
    rows.push_back(found);
  }
  const bool keep = !FLAGS_output.empty();
  const std::string root =
      keep ? FLAGS_output
           : (std::filesystem::temp_directory_path() /
              ("fls3d_table2_" + std::to_string(::getpid())))
                 .string();
  std::vector<MotionResult> results(rows.size());
  std::string error;
  for (size_t k = 0; k < rows.size(); ++k) {
    std::cerr << "table2: " << rows[k]->motion << " ..." << std::endl;
    if (!RunMotion(*rows[k], JoinPath(root, rows[k]->motion), num_threads,
                   &results[k], &error)) {
      std::cerr << "table2: error: " << error << std::endl;
      if (!keep) std::filesystem::remove_all(root);
      return 2;
    }
  }
  const std::string table = Table(results, Now() - start, num_threads);
  std::cout << table << std::flush;
  if (keep) {
    if (!WriteFileAtomically(JoinPath(root, "table2.md"), table, &error)) {
      std::cerr << "table2: error: " << error << std::endl;
      return 2;
    }
  } else {
    std::filesystem::remove_all(root);
  }
  return 0;
}

}  // namespace
}  // namespace fls3d

int main(int argc, char** argv) {
  gflags::SetUsageMessage(
      "Table II of the paper: simulate, solve and evaluate the six basic "
      "motions.");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  return fls3d::Run();
}
