// Merging the outputs of `fls3d label --shard i/N` runs (label/shard.h):
// one manifest.csv over all shards, as a single run would have written it.
#ifndef FLS3D_LABEL_LABEL_MERGE_H_
#define FLS3D_LABEL_LABEL_MERGE_H_

#include <string>
#include <vector>

#include "label/label_manifest.h"

namespace fls3d {

// Merges the manifests of shard output folders into `output`/manifest.csv,
// rows in triplet order and paths rewritten relative to `output` (the label
// files stay where they are). Checks that the folders are the shards 0..N-1
// of one N over one dataset, each once and each complete (all its frames
// recorded), and that no frame appears twice. `merged` (may be null) gets the
// rows.
bool MergeLabelShards(const std::vector<std::string>& shard_folders,
                      const std::string& output,
                      std::vector<LabelRecord>* merged, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_LABEL_LABEL_MERGE_H_
