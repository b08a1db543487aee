// The labelling issue's throughput goal: frames/s of `fls3d label`'s
// pipeline (label/label_run.h: load, solve, write, record) on 512x128
// frames with every core busy (one worker per core); target >= 0.5 frames/s
// on the project's 2-core machine.
//
//   build/benchmarks/bench_label [--benchmark_filter=512]
//
// Each size renders a noise-free 6-triplet sequence of the mixed-motion
// recipe once (not timed); every iteration labels it into a fresh folder.
#include <benchmark/benchmark.h>
#include <glog/logging.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <thread>

#include "datasets/dataset_generator.h"
#include "datasets/recipe.h"
#include "label/label_run.h"

namespace fls3d {
namespace {

constexpr int kTriplets = 6;

const std::string& SequenceFolder(int rows, int cols) {
  static std::map<std::pair<int, int>, std::string> folders;
  auto it = folders.find({rows, cols});
  if (it != folders.end()) return it->second;
  Recipe recipe;
  std::string error;
  CHECK(
      ReadRecipe(std::string(FLS3D_SOURCE_DIR) + "/datasets/recipes/mixed.json",
                 &recipe, &error))
      << error;
  recipe.sonar.num_range_bins = rows;
  recipe.sonar.num_beams = cols;
  GenerateOptions options;
  options.triplets = kTriplets;
  const std::string folder =
      (std::filesystem::temp_directory_path() /
       ("fls3d_bench_label_" + std::to_string(rows) + "x" +
        std::to_string(cols) + "_" + std::to_string(::getpid())))
          .string();
  std::filesystem::remove_all(folder);
  GenerateSummary summary;
  CHECK(GenerateSequence(recipe, options, folder, &summary, &error)) << error;
  return folders[{rows, cols}] = folder;
}

// User + system CPU time of the process so far.
double CpuSeconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void BM_LabelSequence(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  const std::string& folder = SequenceFolder(rows, cols);
  LabelRunOptions options;  // one worker per core
  double seconds = 0.0, cpu_seconds = 0.0;
  int frames = 0, iteration = 0;
  LabelRunSummary summary;
  for (auto _ : state) {
    const std::string output = folder + "_out" + std::to_string(iteration++);
    std::string error;
    const double cpu_start = CpuSeconds();
    CHECK(RunLabelling(options, folder, output, &summary, &error)) << error;
    CHECK_EQ(summary.num_labelled, kTriplets);
    seconds += summary.seconds;
    cpu_seconds += CpuSeconds() - cpu_start;
    frames += summary.num_labelled;
    std::filesystem::remove_all(output);
  }
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  state.counters["frames_per_s"] = frames / seconds;
  // On a shared machine the wall-clock rate depends on the other load; the
  // CPU time per frame does not, and the workers share nothing, so
  // cores / cpu_s_per_frame is the rate with every core free.
  const double cores = std::thread::hardware_concurrency();
  state.counters["cpu_s_per_frame"] = cpu_seconds / frames;
  state.counters["frames_per_s_free_cores"] = cores * frames / cpu_seconds;
  state.counters["workers"] = cores;
  state.counters["peak_rss_MiB"] = usage.ru_maxrss / 1024.0;
}
BENCHMARK(BM_LabelSequence)
    ->Args({128, 32})
    ->Args({512, 128})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace fls3d

BENCHMARK_MAIN();
