#include "writers/network_outputs.h"

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/npy_file.h"

namespace fls3d {

std::string NetworkReportJson(const NetworkReport& r) {
  const nlohmann::json json = {{"frame", r.frame},
                               {"method", "network"},
                               {"model", r.model},
                               {"termination", "NETWORK_INFERENCE"},
                               {"iterations", 0},
                               {"num_pixels", r.num_pixels},
                               {"initial_cost", r.initial_cost},
                               {"final_cost", r.final_cost},
                               {"reconstruction_cost", r.reconstruction_cost},
                               {"smoothness_cost", r.smoothness_cost},
                               {"inference_seconds", r.inference_seconds},
                               {"wall_time_s", r.wall_time_s}};
  return json.dump(2) + "\n";
}

bool WriteNetworkOutputs(const std::string& folder, const std::string& name,
                         const Image& elevation_rad,
                         const NetworkReport& report, std::string* error) {
  AtomicFileGroup group;  // both files, or neither
  return WriteNpyFloat32(JoinPath(folder, name + ".elevation.npy"),
                         elevation_rad, error) &&
         WriteFileAtomically(JoinPath(folder, name + ".report.json"),
                             NetworkReportJson(report), error) &&
         group.Commit(error);
}

}  // namespace fls3d
