#include "label/shard.h"

#include <charconv>

#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;

bool ParseInt(const std::string& text, int* value) {
  const char* last = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), last, *value);
  return !text.empty() && r.ec == std::errc() && r.ptr == last;
}

}  // namespace

std::string Shard::ToString() const {
  return std::to_string(index) + "/" + std::to_string(count);
}

bool Shard::Check(std::string* error) const {
  if (count < 1) {
    return Fail(error,
                "shard count " + std::to_string(count) + " must be >= 1");
  }
  if (index < 0 || index >= count) {
    return Fail(error, "shard index " + std::to_string(index) +
                           " must be in [0, " + std::to_string(count) +
                           ") (shards are numbered from 0)");
  }
  return true;
}

bool ParseShard(const std::string& text, Shard* shard, std::string* error) {
  if (text.empty()) {
    *shard = Shard();
    return true;
  }
  const size_t slash = text.find('/');
  Shard parsed;
  if (slash == std::string::npos ||
      !ParseInt(text.substr(0, slash), &parsed.index) ||
      !ParseInt(text.substr(slash + 1), &parsed.count)) {
    return Fail(error, "'" + text +
                           "' is not of the form i/N (shard i of N, e.g. 0/4)");
  }
  std::string why;
  if (!parsed.Check(&why)) return Fail(error, "'" + text + "': " + why);
  *shard = parsed;
  return true;
}

}  // namespace fls3d
