#include "io/json_int.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace fls3d {

JsonIntError IntFromJson(const nlohmann::json& value, int* out) {
  if (!value.is_number()) return JsonIntError::kNotANumber;
  constexpr int64_t kMin = std::numeric_limits<int>::min();
  constexpr int64_t kMax = std::numeric_limits<int>::max();
  if (value.is_number_unsigned()) {
    const uint64_t v = value.get<uint64_t>();
    if (v > static_cast<uint64_t>(kMax)) return JsonIntError::kOutOfRange;
    *out = static_cast<int>(v);
    return JsonIntError::kNone;
  }
  if (value.is_number_integer()) {
    const int64_t v = value.get<int64_t>();
    if (v < kMin || v > kMax) return JsonIntError::kOutOfRange;
    *out = static_cast<int>(v);
    return JsonIntError::kNone;
  }
  const double v = value.get<double>();
  if (!std::isfinite(v) || v != std::floor(v)) {
    return JsonIntError::kNotAnInteger;
  }
  // Compared as doubles before the conversion, which is only defined inside.
  if (v < static_cast<double>(kMin) || v > static_cast<double>(kMax)) {
    return JsonIntError::kOutOfRange;
  }
  *out = static_cast<int>(v);
  return JsonIntError::kNone;
}

const char* JsonIntErrorText(JsonIntError error) {
  switch (error) {
    case JsonIntError::kNone:
      return "";
    case JsonIntError::kNotANumber:
      return "is not a number, expected an integer";
    case JsonIntError::kNotAnInteger:
      return "is not an integer";
    case JsonIntError::kOutOfRange:
      return "is out of the integer range";
  }
  return "";
}

}  // namespace fls3d
