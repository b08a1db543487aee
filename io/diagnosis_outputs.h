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
//                        fraction), polar and fan view, for people
#ifndef FLS3D_IO_DIAGNOSIS_OUTPUTS_H_
#define FLS3D_IO_DIAGNOSIS_OUTPUTS_H_

#include <string>

#include "solver/elevation_diagnosis.h"
#include "solver/motion_observability.h"

namespace fls3d {

// How often the actual error |φ̂ - φ| falls within k σ, over pixels with an
// estimate, a truth and a finite σ.
struct SigmaCalibration {
  int num_pixels = 0;
  double within_1_sigma = 0.0;  // share, 0..1 (Gaussian: 0.683)
  double within_2_sigma = 0.0;  // (Gaussian: 0.954)
  double within_3_sigma = 0.0;  // (Gaussian: 0.997)
};
SigmaCalibration CalibrateSigma(const Image& estimate, const Image& truth,
                                const Image& sigma);

// What the report holds besides the diagnosis at the solution; pointers may
// be null.
struct DiagnosisContext {
  const ElevationDiagnosis* at_truth = nullptr;
  const SigmaCalibration* calibration = nullptr;
  // The image-free analysis of each source's motion (motion-field
  // --verdict), in source order.
  std::vector<MotionObservability> motions;
};

std::string DiagnosisJson(const std::string& name,
                          const DiagnosisOptions& options,
                          const ElevationDiagnosis& diagnosis,
                          const DiagnosisContext& context);

// Writes the four files into `folder`, each atomically, the JSON last.
bool WriteDiagnosisOutputs(const std::string& folder, const std::string& name,
                           const SonarModel& sonar,
                           const DiagnosisOptions& options,
                           const ElevationDiagnosis& diagnosis,
                           const DiagnosisContext& context, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_DIAGNOSIS_OUTPUTS_H_
