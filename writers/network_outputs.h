// The outputs of `fls3d infer` for one target frame NAME (FORMAT.md):
// NAME.elevation.npy (<f4, radians, NaN outside the mask) and
// NAME.report.json with the fields FORMAT.md asks of a report, filled in for
// a network: termination "NETWORK_INFERENCE", iterations 0, initial_cost =
// the paper's loss (Eq. 17) of the zero-elevation map, final_cost = that of
// the prediction; plus the model, its per-term costs and the timings.
#ifndef FLS3D_WRITERS_NETWORK_OUTPUTS_H_
#define FLS3D_WRITERS_NETWORK_OUTPUTS_H_

#include <string>

#include "solver/image.h"

namespace fls3d {

struct NetworkReport {
  std::string frame;
  std::string model;  // the model file
  int num_pixels = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double reconstruction_cost = 0.0;
  double smoothness_cost = 0.0;
  double inference_seconds = 0.0;  // forward pass
  double wall_time_s = 0.0;        // load, forward, scoring
};

std::string NetworkReportJson(const NetworkReport& report);

// Writes both files atomically (elevation first, report last).
bool WriteNetworkOutputs(const std::string& folder, const std::string& name,
                         const Image& elevation_rad,
                         const NetworkReport& report, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_WRITERS_NETWORK_OUTPUTS_H_
