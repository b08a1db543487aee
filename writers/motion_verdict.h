// The outputs of `fls3d motion-field --verdict`
// (solver/motion_observability.h):
//   verdict.json            the verdict, the thresholds and the sensitivity
//                           summaries of the motion and of each component
//   motion_sensitivity.png  the aperture displacement D [px] per pixel, polar
//                           and fan view, for people
#ifndef FLS3D_WRITERS_MOTION_VERDICT_H_
#define FLS3D_WRITERS_MOTION_VERDICT_H_

#include <string>

#include "solver/motion_observability.h"

namespace fls3d {

// The verdict as JSON text (fields in docs/format_extensions.md).
std::string MotionVerdictJson(const SonarModel& sonar, const Twist& twist,
                              const MotionObservabilityOptions& options,
                              const MotionObservability& result);

// Lines for people: "verdict: effective (dominant component wx)", then the
// motion's and each component's D percentiles.
std::string MotionVerdictReport(const MotionObservabilityOptions& options,
                                const MotionObservability& result);

// Writes motion_sensitivity.png, then verdict.json, into `folder`, each
// atomically. False with "path: reason" on failure.
bool WriteMotionVerdict(const std::string& folder, const SonarModel& sonar,
                        const Twist& twist,
                        const MotionObservabilityOptions& options,
                        const MotionObservability& result, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_WRITERS_MOTION_VERDICT_H_
