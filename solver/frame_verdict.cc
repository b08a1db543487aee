#include "solver/frame_verdict.h"

#include "solver/check_error.h"

namespace fls3d {

const char* ToString(FrameVerdict verdict) {
  switch (verdict) {
    case FrameVerdict::kDegenerate:
      return "degenerate";
    case FrameVerdict::kWeak:
      return "weak";
    case FrameVerdict::kEffective:
      return "effective";
    case FrameVerdict::kUnexplained:
      return "unexplained";
  }
  return "unknown";
}

bool FrameVerdictFromString(const std::string& name, FrameVerdict* verdict,
                            std::string* error) {
  for (FrameVerdict v :
       {FrameVerdict::kDegenerate, FrameVerdict::kWeak,
        FrameVerdict::kEffective, FrameVerdict::kUnexplained}) {
    if (name == ToString(v)) {
      *verdict = v;
      return true;
    }
  }
  return check::Fail(error, "verdict = '" + name +
                                "' must be 'degenerate', 'weak', 'effective' "
                                "or 'unexplained'");
}

}  // namespace fls3d
