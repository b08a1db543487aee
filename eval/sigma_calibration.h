// How well a σ map predicts the actual error |φ̂ − φ| of an elevation map,
// against ground truth: the share of errors within 1 and 2 σ (a Gaussian
// gives 0.683 and 0.954), the root mean square of z = error / σ (1 when σ
// is the error's true scale; 0.08 when σ is 12 times too large), and the
// median σ over the median error. The same per band of σ (the pixels sorted
// by σ and cut into bands of equal count), the reliability diagram: in a
// calibrated map each band's RMS error equals its RMS σ.
#ifndef FLS3D_EVAL_SIGMA_CALIBRATION_H_
#define FLS3D_EVAL_SIGMA_CALIBRATION_H_

#include <vector>

#include "solver/image.h"

namespace fls3d {

struct SigmaCalibrationStats {
  int num_pixels = 0;
  double sigma_lo_rad = 0.0;  // σ range of the pixels
  double sigma_hi_rad = 0.0;
  double rms_sigma_rad = 0.0;
  double rms_error_rad = 0.0;
  double within_1_sigma = 0.0;  // shares, 0..1
  double within_2_sigma = 0.0;
  double within_3_sigma = 0.0;
  double rms_z = 0.0;
  double median_sigma_over_abs_error = 0.0;  // median σ / median |error|
};

struct SigmaCalibration : SigmaCalibrationStats {
  std::vector<SigmaCalibrationStats> bands;  // by increasing σ
};

// Over the pixels where `estimate`, `truth` and `sigma` (same size) are all
// finite and σ > 0; `num_bands` >= 1 bands of σ (fewer when there are fewer
// pixels). All zero when no pixel qualifies.
SigmaCalibration CalibrateSigma(const Image& estimate, const Image& truth,
                                const Image& sigma, int num_bands = 8);

}  // namespace fls3d

#endif  // FLS3D_EVAL_SIGMA_CALIBRATION_H_
