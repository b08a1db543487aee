// Labels one target frame: load its triplet, solve (solver/
// elevation_solver.h), diagnose the solution (solver/elevation_diagnosis.h),
// write the label files and, last, the completion record
// (label/label_outputs.h). The one place where a frame's labels are decided,
// shared by `fls3d label` and library users.
//
// Training mask (NAME.mask.png / .mask.npy): the pixels a network should be
// trained on, solved ∧ confident ∧ converged:
//   solved      a finite elevation (a source sees the pixel)
//   confident   the posterior σ (the label's predicted RMS error, validated
//               against simulated truth: docs/sigma.md) < max_sigma_fraction
//               × aperture; the pixels a source does not see, shadows and
//               featureless seabed have a large σ and are left out
//   converged   the solve is usable (Ceres's IsSolutionUsable: converged, or
//               stopped at the iteration cap with a finite, lower cost: a
//               solve cut short by max_iterations still gives a label, since
//               the error stops improving long before the cost does)
// and empty for a degenerate frame (diagnosis verdict) or an unusable solve.
// NAME.sigma.npy is the posterior σ, NAME.diagnosis.json the diagnosis
// (FORMAT.md), both for every frame that was solved.
#ifndef FLS3D_LABEL_LABEL_FRAME_H_
#define FLS3D_LABEL_LABEL_FRAME_H_

#include <ceres/context.h>

#include <string>

#include "io/sequence.h"
#include "label/label_manifest.h"
#include "solver/elevation_diagnosis.h"
#include "solver/elevation_solver.h"

namespace fls3d {

struct LabelFrameOptions {
  // The solve of each frame. num_threads and context are overridden by the
  // caller's worker (one thread and one Ceres context per worker).
  ElevationSolverOptions solver;
  // The diagnosis of each solution; `posterior` must stay on (σ is a label).
  DiagnosisOptions diagnosis;
  // A pixel is trained on when its posterior σ < this × aperture; in (0, 1].
  double max_sigma_fraction = 0.1;

  bool Check(std::string* error) const;
};

// Labels `triplet` (at position `index` of the sequence's triplets) into
// `output` (an existing folder). `sonar` is built from sequence.sonar;
// `context` (may be null) is the worker's Ceres context. Never fails as a
// whole: a frame that cannot be labelled gets status failed and the reason
// in record->error. The record's paths are relative to `output`. The
// completion record is written after the label files (for a failed frame
// too, so that the manifest can list it; it is retried on the next run).
void LabelFrame(const LabelFrameOptions& options, const Sequence& sequence,
                const SonarModel& sonar, int index, const Triplet& triplet,
                ceres::Context* context, const std::string& output,
                LabelRecord* record);

}  // namespace fls3d

#endif  // FLS3D_LABEL_LABEL_FRAME_H_
