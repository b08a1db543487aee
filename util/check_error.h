// The error plumbing of every options struct's Check(): one home for it.
#ifndef FLS3D_UTIL_CHECK_ERROR_H_
#define FLS3D_UTIL_CHECK_ERROR_H_

#include <sstream>
#include <string>

namespace fls3d {
namespace check {

// Stores `message` in `*error` (when non-null) and returns false, so that a
// Check() can `return Fail(error, ...)`.
inline bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

// A number as the messages print it (shortest stream form: 0.5, 1e-06).
inline std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace check
}  // namespace fls3d

#endif  // FLS3D_UTIL_CHECK_ERROR_H_
