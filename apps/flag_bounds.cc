// The bounds of the flags that size allocations (apps/command.h), apart
// from gflags so that the Python module applies the same rule and message.
#include <charconv>

#include "apps/command.h"
#include "io/excerpt.h"
#include "solver/sonar_model.h"
#include "util/thread_pool.h"

namespace fls3d {

int MaxThreads() { return 8 * ResolveThreadCount(0); }

const std::vector<FlagBound>& FlagBounds() {
  static const std::vector<FlagBound> bounds = {
      {"threads", 0, MaxThreads(), "(0 = one per core; at most 8 per core)"},
      // The sweep holds a cost per hypothesis and pixel; 1000 steps across
      // the aperture are far finer than any range resolution needs.
      {"sweep_hypotheses", 2, 1000, "(elevation hypotheses of the sweep)"},
      {"triplets", 0, 100000, "(triplets per split; 0 = the recipe's)"},
      {"range_bins", 0, kMaxRangeBins, "(0 = one bin per ARIS sample)"},
  };
  return bounds;
}

bool CheckFlagBound(const FlagBound& bound, const std::string& text,
                    std::string* error) {
  int64_t value = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (r.ec == std::errc() && r.ptr == text.data() + text.size() &&
      value >= bound.min && value <= bound.max) {
    return true;
  }
  *error = "flag --" + std::string(bound.name) + " = " + Excerpt(text) +
           " must be in [" + std::to_string(bound.min) + ", " +
           std::to_string(bound.max) + "] " + bound.meaning;
  return false;
}

}  // namespace fls3d
