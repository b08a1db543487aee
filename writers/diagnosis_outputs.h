// The outputs of `fls3d diagnose` for one target frame NAME (FORMAT.md
// names, extensions in docs/format_extensions.md):
//   NAME.diagnosis.json  degenerate, observable_fraction, num_pixels, the
//                        thresholds, the verdict, rank, σ medians, timings;
//                        with ground truth, the same at the truth and the
//                        calibration of σ against the actual error
//   NAME.sigma.npy       <f4 (H, W) posterior σ(φ) [rad], NaN unsolved
//   NAME.sigma_data.npy  <f4 (H, W) data-only σ(φ) [rad], +inf where the
//                        data give no information, NaN unsolved
//   NAME.diagnosis.png   σ_data and σ heat maps (log scale of the aperture
//                        fraction; σ over its 1st-99th percentile), polar
//                        and fan view, for people
//   NAME.reliability.png with ground truth: the reliability diagram, each
//                        band of σ's RMS error against its RMS σ
#ifndef FLS3D_WRITERS_DIAGNOSIS_OUTPUTS_H_
#define FLS3D_WRITERS_DIAGNOSIS_OUTPUTS_H_

#include <string>

#include "eval/sigma_calibration.h"
#include "solver/elevation_diagnosis.h"
#include "solver/motion_observability.h"

namespace fls3d {

// What the report holds besides the diagnosis at the solution; pointers may
// be null.
struct DiagnosisContext {
  const ElevationDiagnosis* at_truth = nullptr;
  const SigmaCalibration* calibration = nullptr;
  // The image-free analysis of each source's motion (motion-field
  // --verdict), in source order.
  std::vector<MotionObservability> motions;
  // --refine_motion: the solve whose refined motions and their posterior
  // (io/motion_json.h) the report adds as `refined_motions`.
  const ElevationSolution* refined = nullptr;
};

std::string DiagnosisJson(const std::string& name,
                          const DiagnosisOptions& options,
                          const ElevationDiagnosis& diagnosis,
                          const DiagnosisContext& context);

// Writes the files into `folder`, each atomically, the JSON last.
bool WriteDiagnosisOutputs(const std::string& folder, const std::string& name,
                           const SonarModel& sonar,
                           const DiagnosisOptions& options,
                           const ElevationDiagnosis& diagnosis,
                           const DiagnosisContext& context, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_WRITERS_DIAGNOSIS_OUTPUTS_H_
