// Solves the first triplet of a sequence folder with the installed fls3d
// library and prints its elevation error against the folder's ground truth:
//   solve_sample <sequence folder>   (e.g. fls3d's datasets/sample)
#include <iostream>
#include <string>

#include "eval/elevation_error.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: solve_sample <sequence folder>\n";
    return 2;
  }
  fls3d::Sequence seq;
  std::string error;
  if (!fls3d::LoadSequence(argv[1], &seq, &error) || seq.triplets.empty()) {
    std::cerr << "solve_sample: error: "
              << (error.empty() ? "no triplet" : error) << "\n";
    return 1;
  }
  const fls3d::SonarModel sonar(seq.sonar);
  fls3d::TripletData data;
  fls3d::ElevationSolution solution;
  fls3d::SolveSummary summary;
  if (!fls3d::LoadTripletData(seq, seq.triplets[0], sonar, &data, &error) ||
      !fls3d::SolveElevation(fls3d::ElevationSolverOptions(), data.problem,
                             &solution, &summary, &error)) {
    std::cerr << "solve_sample: error: " << error << "\n";
    return 1;
  }
  if (!data.has_truth) {
    std::cerr << "solve_sample: error: " << seq.triplets[0].target
              << " has no ground truth (elevation/NAME.npy)\n";
    return 1;
  }
  const fls3d::ElevationErrorStats stats =
      fls3d::CompareElevation(solution.elevation_rad, data.truth_elevation_rad);
  std::cout << seq.triplets[0].target << ": MAE " << stats.mae_rad
            << " rad over " << stats.num_pixels << " pixels\n";
  return 0;
}
