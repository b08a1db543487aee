// The README's "Solving one frame from C++" example, kept compiling and
// working: the same calls on the shipped sample sequence.
#include <gtest/gtest.h>

#include <cmath>

#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"
#include "writers/solve_outputs.h"

namespace fls3d {
namespace {

TEST(LibraryExampleTest, SolvesTheSampleRollTripletFromTheReadme) {
  fls3d::Sequence seq;
  std::string error;
  ASSERT_TRUE(fls3d::LoadSequence(
      std::string(FLS3D_SOURCE_DIR) + "/datasets/sample", &seq, &error))
      << error;
  const fls3d::SonarModel sonar(seq.sonar);
  fls3d::TripletData data;
  ASSERT_TRUE(
      fls3d::LoadTripletData(seq, seq.triplets[0], sonar, &data, &error))
      << error;
  fls3d::ElevationSolution solution;
  fls3d::SolveSummary summary;
  ASSERT_TRUE(fls3d::SolveElevation(fls3d::ElevationSolverOptions(),
                                    data.problem, &solution, &summary, &error))
      << error;
  EXPECT_TRUE(summary.usable);
  EXPECT_GT(solution.num_solved_pixels, 0.9 * solution.num_mask_pixels);
  ASSERT_TRUE(data.has_truth);
  // The sample's first triplet is the w_x one: the solve must beat the best
  // constant guess (φ = the mean truth) by a wide margin. Measured 0.018 rad
  // MAE against about 0.06 for a constant.
  const ElevationErrorStats solved =
      CompareElevation(solution.elevation_rad, data.truth_elevation_rad);
  double mean = 0.0;
  int n = 0;
  for (float t : data.truth_elevation_rad.values()) {
    if (std::isfinite(t)) mean += t, ++n;
  }
  Image constant(sonar.rows(), sonar.cols(), static_cast<float>(mean / n));
  const ElevationErrorStats flat =
      CompareElevation(constant, data.truth_elevation_rad);
  EXPECT_LT(solved.mae_rad, 0.5 * flat.mae_rad)
      << solved.mae_rad << " vs constant " << flat.mae_rad;
}

}  // namespace
}  // namespace fls3d
