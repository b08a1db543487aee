// A bad value as error messages quote it: at most kExcerptChars characters,
// then "... (N characters)". A 200 MB junk line in frames.csv is then not
// echoed whole (issue 21, case 9).
#ifndef FLS3D_IO_EXCERPT_H_
#define FLS3D_IO_EXCERPT_H_

#include <cstddef>
#include <string>

namespace fls3d {

constexpr size_t kExcerptChars = 80;

inline std::string Excerpt(const std::string& value) {
  if (value.size() <= kExcerptChars) return value;
  return value.substr(0, kExcerptChars) + "... (" +
         std::to_string(value.size()) + " characters)";
}

}  // namespace fls3d

#endif  // FLS3D_IO_EXCERPT_H_
