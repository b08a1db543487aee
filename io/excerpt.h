// A bad value as error messages quote it: control characters written as
// escapes (\n, \t, \xNN), so that the message stays one line whatever the
// input holds, and at most kExcerptChars characters of the value, then
// "... (N characters)". A 200 MB junk line in frames.csv is then not echoed
// whole (issue 21, case 9), and a .npy header's newline inside a tuple does
// not split the error in two (found by fuzz/npy_fuzzer.cc).
#ifndef FLS3D_IO_EXCERPT_H_
#define FLS3D_IO_EXCERPT_H_

#include <cstddef>
#include <string>

namespace fls3d {

constexpr size_t kExcerptChars = 80;

// `value` with every byte below 0x20 and 0x7f as an escape.
inline std::string EscapeControlCharacters(const std::string& value) {
  std::string escaped;
  escaped.reserve(value.size());
  for (const char c : value) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7f) {
      escaped += c;
    } else if (c == '\n') {
      escaped += "\\n";
    } else if (c == '\r') {
      escaped += "\\r";
    } else if (c == '\t') {
      escaped += "\\t";
    } else {
      constexpr char kHex[] = "0123456789abcdef";
      escaped += "\\x";
      escaped += kHex[byte >> 4];
      escaped += kHex[byte & 0xf];
    }
  }
  return escaped;
}

inline std::string Excerpt(const std::string& value) {
  if (value.size() <= kExcerptChars) return EscapeControlCharacters(value);
  return EscapeControlCharacters(value.substr(0, kExcerptChars)) + "... (" +
         std::to_string(value.size()) + " characters)";
}

}  // namespace fls3d

#endif  // FLS3D_IO_EXCERPT_H_
