#include "io/triplet_problem.h"

namespace fls3d {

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
    problem.sources.push_back(std::move(source));
  }
  return true;
}

}  // namespace fls3d
