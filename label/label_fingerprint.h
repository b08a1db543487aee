// The fingerprint of what one frame's labels are computed from: the bytes of
// sonar.json, the target's and both sources' images (and masks, and the
// target's ground truth when present), the three frames' poses, and every
// option that changes a label. `fls3d label` stores it in the completion
// record (NAME.done) and a resumed run skips a frame only when the record's
// fingerprint equals the one of the inputs it is given now; otherwise the
// frame is labelled again (issue 21, case 1: a resume on a changed dataset
// must not keep the old labels).
//
// The hash is 64-bit FNV-1a over a tagged serialization, written as 16 hex
// digits: a guard against honest mistakes (another dataset in the same
// output folder, edited poses, other flags), not against forgery.
#ifndef FLS3D_LABEL_LABEL_FINGERPRINT_H_
#define FLS3D_LABEL_LABEL_FINGERPRINT_H_

#include <string>

#include "io/sequence.h"
#include "label/label_frame.h"

namespace fls3d {

// The options part: every field of the solver and diagnosis options that
// changes a label (not threads, context or verbosity). A new option that
// changes results must be added in label_fingerprint.cc.
std::string LabelOptionsText(const LabelFrameOptions& options);

// The fingerprint of `triplet` of `sequence` under `options`. False, with
// the file that cannot be read, when an input is missing.
bool LabelFingerprint(const LabelFrameOptions& options,
                      const Sequence& sequence, const Triplet& triplet,
                      std::string* fingerprint, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_LABEL_LABEL_FINGERPRINT_H_
