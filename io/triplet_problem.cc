#include "io/triplet_problem.h"

#include <cmath>

namespace fls3d {

Eigen::Matrix<double, 6, 1> MotionPriorSigma(const FramePose& source,
                                             const FramePose& target) {
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();
  if (source.rot_sigma_rad <= 0.0 || target.rot_sigma_rad <= 0.0) {
    return sigma;
  }
  sigma.head<3>().setConstant(
      std::hypot(source.rot_sigma_rad, target.rot_sigma_rad));
  sigma.tail<3>().setConstant(
      std::hypot(source.trans_sigma_m, target.trans_sigma_m));
  return sigma;
}

namespace {

// The frame of that name in frames_true.csv, or nullptr.
const FramePose* TrueFrame(const Sequence& sequence, const std::string& name) {
  for (const FramePose& frame : sequence.true_frames) {
    if (frame.name == name) return &frame;
  }
  return nullptr;
}

// data->true_motion_correction from frames_true.csv, when it has all three.
void TrueMotionCorrection(const Sequence& sequence, const Triplet& triplet,
                          TripletData* data) {
  const FramePose* target = TrueFrame(sequence, triplet.target);
  const FramePose* sources[2] = {TrueFrame(sequence, triplet.prev),
                                 TrueFrame(sequence, triplet.next)};
  if (target == nullptr || sources[0] == nullptr || sources[1] == nullptr) {
    return;
  }
  for (int s = 0; s < 2; ++s) {
    const Rigid3d truth = SourceFromTarget(sources[s]->world_from_sonar,
                                           target->world_from_sonar);
    data->true_motion_correction.push_back(
        MotionDifference(truth, data->problem.sources[s].source_from_target));
  }
}

}  // namespace

bool LoadTripletData(const Sequence& sequence, const Triplet& triplet,
                     const SonarModel& sonar, TripletData* data,
                     std::string* error) {
  *data = TripletData();
  const int target_index = sequence.FrameIndex(triplet.target);
  if (target_index < 0) {
    *error =
        sequence.root + ": frame '" + triplet.target + "' is not in frames.csv";
    return false;
  }
  ElevationProblemData& problem = data->problem;
  problem.sonar = &sonar;
  if (!LoadImage(sequence, triplet.target, &problem.target, error) ||
      !LoadMask(sequence, triplet.target, problem.target, &problem.mask,
                error) ||
      !LoadGroundTruthElevation(sequence, triplet.target,
                                &data->truth_elevation_rad, &data->has_truth,
                                error)) {
    return false;
  }
  const Rigid3d& world_from_target =
      sequence.frames[target_index].world_from_sonar;
  for (const std::string& name : {triplet.prev, triplet.next}) {
    const int index = sequence.FrameIndex(name);
    if (index < 0) {
      *error = sequence.root + ": frame '" + name + "' is not in frames.csv";
      return false;
    }
    ElevationSource source;
    if (!LoadImage(sequence, name, &source.image, error)) return false;
    source.source_from_target = SourceFromTarget(
        sequence.frames[index].world_from_sonar, world_from_target);
    source.motion_prior_sigma =
        MotionPriorSigma(sequence.frames[index], sequence.frames[target_index]);
    problem.sources.push_back(std::move(source));
  }
  TrueMotionCorrection(sequence, triplet, data);
  return true;
}

}  // namespace fls3d
