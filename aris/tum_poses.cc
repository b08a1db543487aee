#include "aris/tum_poses.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/atomic_file.h"
#include "io/csv_table.h"

namespace fls3d {

bool ReadTumPoses(const std::string& path, std::vector<TimedPose>* poses,
                  std::string* error) {
  static const char* kFields[] = {"timestamp", "tx", "ty", "tz",
                                  "qx",        "qy", "qz", "qw"};
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  std::vector<TimedPose> result;
  std::istringstream lines(text);
  std::string line;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream words(line);
    std::vector<std::string> fields;
    std::string word;
    while (words >> word) fields.push_back(word);
    if (fields.size() != 8) {
      *error = path + ":" + std::to_string(line_number) +
               ": expected 8 fields (timestamp tx ty tz qx qy qz qw), got " +
               std::to_string(fields.size());
      return false;
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!csv::ParseFiniteDouble(fields[i], path, line_number, kFields[i],
                                  &v[i], error)) {
        return false;
      }
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // (w, x, y, z)
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      *error = path + ":" + std::to_string(line_number) + ": quaternion norm " +
               std::to_string(q.norm()) + " is not 1 (tolerance 1e-3)";
      return false;
    }
    if (!result.empty() && !(v[0] > result.back().time_s)) {
      *error = path + ":" + std::to_string(line_number) + ": timestamp " +
               fields[0] + " is not after the previous one";
      return false;
    }
    TimedPose pose;
    pose.time_s = v[0];
    pose.world_from_sonar =
        Rigid3d(q.normalized(), Eigen::Vector3d(v[1], v[2], v[3]));
    result.push_back(pose);
  }
  if (result.empty()) {
    *error = path +
             ": no poses (expected lines 'timestamp tx ty tz qx qy qz "
             "qw')";
    return false;
  }
  *poses = std::move(result);
  return true;
}

int NearestPose(const std::vector<TimedPose>& poses, double time_s,
                double tolerance_s) {
  if (poses.empty()) return -1;
  const auto it = std::lower_bound(
      poses.begin(), poses.end(), time_s,
      [](const TimedPose& pose, double t) { return pose.time_s < t; });
  const int upper = static_cast<int>(it - poses.begin());
  int best = -1;
  double best_dt = 0.0;
  for (int candidate : {upper - 1, upper}) {
    if (candidate < 0 || candidate >= static_cast<int>(poses.size())) continue;
    const double dt = std::abs(poses[candidate].time_s - time_s);
    if (best < 0 || dt < best_dt) {
      best = candidate;
      best_dt = dt;
    }
  }
  return best_dt <= tolerance_s ? best : -1;
}

}  // namespace fls3d
