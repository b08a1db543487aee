// The outputs of `fls3d eval` (docs/format_extensions.md), in the folder
// given by --output:
//   eval_frames.csv   one row per frame: `frame`, then every metric of
//                     MetricValues (eval/frame_metrics.h)
//   eval_summary.csv  rows `mean`, `median`, `count` (frames with a defined
//                     value) of the same columns
//   eval.json         the options, `cloud_truth` ("surface" or "grid"),
//                     every frame and the aggregate
//   eval.md           which ground-truth cloud was used (the dense surface
//                     or the pixel grid), then a Markdown table of the
//                     Table II metrics per frame, both halves of the CD and
//                     of each f-score, then the mean and the median
// Undefined values (e.g. the chamfer distance of an empty prediction) are
// `nan` in CSV and Markdown, `null` in JSON.
#ifndef FLS3D_WRITERS_EVAL_OUTPUTS_H_
#define FLS3D_WRITERS_EVAL_OUTPUTS_H_

#include <string>
#include <vector>

#include "eval/frame_metrics.h"

namespace fls3d {

// Where the evaluated data came from, recorded in eval.json.
struct EvalProvenance {
  std::string dataset;      // the sequence folder
  std::string predictions;  // the folder of NAME.elevation.npy files
};

std::string EvalFramesCsv(const std::vector<FrameMetrics>& frames);
std::string EvalSummaryCsv(const std::vector<MetricAggregate>& aggregate);
std::string EvalJson(const EvalProvenance& provenance,
                     const EvalOptions& options,
                     const std::vector<FrameMetrics>& frames,
                     const std::vector<MetricAggregate>& aggregate);
std::string EvalMarkdown(const std::vector<FrameMetrics>& frames,
                         const std::vector<MetricAggregate>& aggregate);

// Writes the four files into `folder` (which must exist), each atomically.
bool WriteEvalOutputs(const std::string& folder,
                      const EvalProvenance& provenance,
                      const EvalOptions& options,
                      const std::vector<FrameMetrics>& frames,
                      std::string* error);

}  // namespace fls3d

#endif  // FLS3D_WRITERS_EVAL_OUTPUTS_H_
