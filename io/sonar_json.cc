#include "io/sonar_json.h"

#include <cctype>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "io/atomic_file.h"
#include "io/excerpt.h"
#include "io/json_int.h"

namespace fls3d {
namespace {

using Json = nlohmann::json;

// The value as it appeared, for messages (e.g. "abc" with its quotes).
std::string Quote(const Json& value) {
  return Excerpt(value.dump(-1, ' ', false, Json::error_handler_t::replace));
}

std::string TypeName(const Json& value) { return value.type_name(); }

bool KeyError(const std::string& source, const std::string& key,
              const std::string& message, std::string* error) {
  *error = source + ": key '" + key + "': " + message;
  return false;
}

bool GetNumber(const Json& root, const std::string& source,
               const std::string& key, double* value, std::string* error) {
  const auto it = root.find(key);
  if (it == root.end()) {
    *error = source + ": missing key '" + key + "'";
    return false;
  }
  if (!it->is_number()) {
    return KeyError(source, key,
                    "value " + Quote(*it) + " is a " + TypeName(*it) +
                        ", expected a number",
                    error);
  }
  *value = it->get<double>();
  return true;
}

// Integers may be written as 128 or 128.0, but not 12.5.
bool GetInt(const Json& root, const std::string& source, const std::string& key,
            int* value, std::string* error) {
  const auto it = root.find(key);
  if (it == root.end()) {
    *error = source + ": missing key '" + key + "'";
    return false;
  }
  if (!it->is_number()) {
    return KeyError(source, key,
                    "value " + Quote(*it) + " is a " + TypeName(*it) +
                        ", expected an integer",
                    error);
  }
  const JsonIntError result = IntFromJson(*it, value);
  if (result != JsonIntError::kNone) {
    return KeyError(source, key,
                    "value " + Quote(*it) + " " + JsonIntErrorText(result),
                    error);
  }
  return true;
}

// SonarGeometry::Check says "field = value must be ..." (field possibly
// indexed, "beam_angles_deg[3]"); sonar.json errors say
// "file: key 'field': value ... must be ...".
std::string CheckErrorToKeyError(const std::string& source,
                                 const std::string& check_error) {
  size_t end = 0;
  while (end < check_error.size() &&
         (std::isalnum(static_cast<unsigned char>(check_error[end])) ||
          check_error[end] == '_' || check_error[end] == '[' ||
          check_error[end] == ']')) {
    ++end;
  }
  const std::string key = check_error.substr(0, end);
  const std::string rest = check_error.substr(end);
  if (key.empty()) return source + ": " + check_error;
  if (rest.compare(0, 3, " = ") == 0) {
    return source + ": key '" + key + "': value " + rest.substr(3);
  }
  return source + ": key '" + key + "': " + check_error;
}

// Parses `text` into `*root`, refusing a key given twice in one object:
// nlohmann keeps the last of duplicated keys, and a sonar.json that says
// num_beams twice is ambiguous (issue 21, case 18).
bool ParseJsonWithoutDuplicateKeys(const std::string& text,
                                   const std::string& source_name, Json* root,
                                   std::string* error) {
  std::vector<std::set<std::string>> keys;  // of each open object
  std::string duplicate;
  const Json::parser_callback_t note_keys =
      [&](int /*depth*/, Json::parse_event_t event, Json& parsed) {
        if (event == Json::parse_event_t::object_start) {
          keys.emplace_back();
        } else if (event == Json::parse_event_t::object_end) {
          if (!keys.empty()) keys.pop_back();
        } else if (event == Json::parse_event_t::key && !keys.empty() &&
                   !keys.back().insert(parsed.get<std::string>()).second &&
                   duplicate.empty()) {
          duplicate = parsed.get<std::string>();
        }
        return true;
      };
  try {
    *root = Json::parse(text, note_keys);
  } catch (const Json::exception& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line L,
    // column C: ...", one line.
    *error = source_name + ": invalid JSON: " + e.what();
    return false;
  }
  if (!duplicate.empty()) {
    return KeyError(source_name, Excerpt(duplicate),
                    "appears twice (which one is meant?)", error);
  }
  return true;
}

// The optional key beam_angles_deg: a non-empty list of numbers.
bool GetBeamAngles(const Json& root, const std::string& source_name,
                   std::vector<double>* angles_deg, std::string* error) {
  const auto beams = root.find("beam_angles_deg");
  if (beams == root.end()) return true;
  if (!beams->is_array()) {
    return KeyError(source_name, "beam_angles_deg",
                    "value " + Quote(*beams) + " is a " + TypeName(*beams) +
                        ", expected a list of numbers",
                    error);
  }
  if (beams->empty()) {
    return KeyError(source_name, "beam_angles_deg",
                    "empty list; omit the key for uniformly spaced beams",
                    error);
  }
  for (size_t j = 0; j < beams->size(); ++j) {
    const Json& angle = (*beams)[j];
    if (!angle.is_number()) {
      return KeyError(source_name, "beam_angles_deg[" + std::to_string(j) + "]",
                      "value " + Quote(angle) + " is a " + TypeName(angle) +
                          ", expected a number",
                      error);
    }
    angles_deg->push_back(angle.get<double>());
  }
  return true;
}

}  // namespace

bool ParseSonarJson(const std::string& text, const std::string& source_name,
                    SonarGeometry* geometry, std::string* error) {
  Json root;
  if (!ParseJsonWithoutDuplicateKeys(text, source_name, &root, error)) {
    return false;
  }
  if (!root.is_object()) {
    *error = source_name + ": expected a JSON object, got a " + TypeName(root);
    return false;
  }
  SonarGeometry result;
  if (!GetNumber(root, source_name, "range_min_m", &result.range_min_m,
                 error) ||
      !GetNumber(root, source_name, "range_max_m", &result.range_max_m,
                 error) ||
      !GetInt(root, source_name, "num_range_bins", &result.num_range_bins,
              error) ||
      !GetInt(root, source_name, "num_beams", &result.num_beams, error) ||
      !GetNumber(root, source_name, "azimuth_fov_deg", &result.azimuth_fov_deg,
                 error) ||
      !GetNumber(root, source_name, "elevation_aperture_deg",
                 &result.elevation_aperture_deg, error) ||
      !GetBeamAngles(root, source_name, &result.beam_angles_deg, error)) {
    return false;
  }
  std::string check_error;
  if (!result.Check(&check_error)) {
    *error = CheckErrorToKeyError(source_name, check_error);
    return false;
  }
  *geometry = std::move(result);
  return true;
}

bool ReadSonarJson(const std::string& path, SonarGeometry* geometry,
                   std::string* error) {
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  return ParseSonarJson(text, path, geometry, error);
}

bool WriteSonarJson(const std::string& path, const SonarGeometry& geometry,
                    std::string* error) {
  std::string check_error;
  if (!geometry.Check(&check_error)) {
    *error = CheckErrorToKeyError(path, check_error);
    return false;
  }
  return WriteFileAtomically(path, SonarJsonText(geometry), error);
}

std::string SonarJsonText(const SonarGeometry& geometry) {
  // ordered_json keeps FORMAT.md's key order; numbers are written in the
  // shortest form that reads back exactly.
  nlohmann::ordered_json root;
  root["range_min_m"] = geometry.range_min_m;
  root["range_max_m"] = geometry.range_max_m;
  root["num_range_bins"] = geometry.num_range_bins;
  root["num_beams"] = geometry.num_beams;
  root["azimuth_fov_deg"] = geometry.azimuth_fov_deg;
  if (!geometry.beam_angles_deg.empty()) {
    root["beam_angles_deg"] = geometry.beam_angles_deg;
  }
  root["elevation_aperture_deg"] = geometry.elevation_aperture_deg;
  return root.dump(2) + "\n";
}

}  // namespace fls3d
