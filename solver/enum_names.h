// String conversions of an enum from one table of (value, name) pairs: the
// ToString / FromString of solver/'s enums (LinearSolver, FrameVerdict,
// MotionVerdict), so that the names and the error listing them come from
// one place.
#ifndef FLS3D_SOLVER_ENUM_NAMES_H_
#define FLS3D_SOLVER_ENUM_NAMES_H_

#include <array>
#include <cstddef>
#include <string>
#include <utility>

#include "util/check_error.h"

namespace fls3d {

template <typename Enum, size_t N>
using EnumNames = std::array<std::pair<Enum, const char*>, N>;

// The name of `value`, or "unknown" for a value not in the table.
template <typename Enum, size_t N>
const char* NameOf(const EnumNames<Enum, N>& names, Enum value) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return "unknown";
}

// The value named `name`; else false with "FIELD = 'NAME' must be 'a',
// 'b' or 'c'".
template <typename Enum, size_t N>
bool ValueOf(const EnumNames<Enum, N>& names, const char* field,
             const std::string& name, Enum* value, std::string* error) {
  std::string valid;
  for (size_t k = 0; k < N; ++k) {
    if (name == names[k].second) {
      *value = names[k].first;
      return true;
    }
    valid += (k == 0       ? "'"
              : k + 1 == N ? " or '"
                           : ", '") +
             std::string(names[k].second) + "'";
  }
  return check::Fail(error,
                     std::string(field) + " = '" + name + "' must be " + valid);
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ENUM_NAMES_H_
