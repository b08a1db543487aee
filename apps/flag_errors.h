// Check() messages in terms of flags: an options struct names its fields
// ("sweep.num_hypotheses = 1 must be >= 2"), the user typed flags
// ("--sweep_hypotheses"). No gflags here, so that the Python module words
// its errors exactly as the CLI (python/bind_options.cc).
#ifndef FLS3D_APPS_FLAG_ERRORS_H_
#define FLS3D_APPS_FLAG_ERRORS_H_

#include <functional>
#include <string>
#include <vector>

namespace fls3d {

// An options struct's field (as its Check() names it, e.g.
// "sweep.num_hypotheses") and the flag that sets it; `converted` when the
// flag is in other units than the field (the message then shows the flag's
// value, not the field's).
struct FieldFlag {
  const char* field;
  const char* flag;
  bool converted = false;
};
using FieldFlags = std::vector<FieldFlag>;

// The fields of ElevationSolverOptions, DiagnosisOptions and LabelRunOptions
// that flags set.
const FieldFlags& SolverFieldFlags();
const FieldFlags& DiagnosisFieldFlags();
const FieldFlags& LabelRunFieldFlags();

// "flag --NAME ..." when `message` starts with a field of `fields`, and
// every other field of `fields` in it as --NAME. For a converted field,
// "FIELD = VALUE must ..." shows flag_value(NAME) instead of VALUE.
std::string FlagError(
    const FieldFlags& fields, const std::string& message,
    const std::function<std::string(const char* flag)>& flag_value = {});

}  // namespace fls3d

#endif  // FLS3D_APPS_FLAG_ERRORS_H_
