#include "solver/frame_verdict.h"

#include "solver/enum_names.h"

namespace fls3d {
namespace {

constexpr EnumNames<FrameVerdict, 4> kNames = {{
    {FrameVerdict::kDegenerate, "degenerate"},
    {FrameVerdict::kWeak, "weak"},
    {FrameVerdict::kEffective, "effective"},
    {FrameVerdict::kUnexplained, "unexplained"},
}};

}  // namespace

const char* ToString(FrameVerdict verdict) { return NameOf(kNames, verdict); }

bool FrameVerdictFromString(const std::string& name, FrameVerdict* verdict,
                            std::string* error) {
  return ValueOf(kNames, "verdict", name, verdict, error);
}

}  // namespace fls3d
