// sonar.json (FORMAT.md): the sensor geometry, read and written with
// nlohmann-json. Unknown keys are ignored; a missing, mistyped or
// out-of-range key is an error naming the file, the key and the value.
#ifndef FLS3D_IO_SONAR_JSON_H_
#define FLS3D_IO_SONAR_JSON_H_

#include <string>

#include "solver/sonar_model.h"

namespace fls3d {

// Parses JSON text; `source_name` (usually the path) prefixes every error.
bool ParseSonarJson(const std::string& text, const std::string& source_name,
                    SonarGeometry* geometry, std::string* error);
bool ReadSonarJson(const std::string& path, SonarGeometry* geometry,
                   std::string* error);
// The JSON text of every field (beam_angles_deg only when non-empty), in
// FORMAT.md's key order.
std::string SonarJsonText(const SonarGeometry& geometry);
// Writes SonarJsonText, atomically, after checking the geometry.
bool WriteSonarJson(const std::string& path, const SonarGeometry& geometry,
                    std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_SONAR_JSON_H_
