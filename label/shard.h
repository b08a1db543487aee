// `--shard i/N`: a deterministic share of a sequence's triplets, so that N
// independent jobs (e.g. a Slurm job array) label a sequence together. The
// share of shard i is every triplet whose index in the sequence's triplet
// list is i modulo N: fixed by the sequence alone, balanced to within one
// frame, and independent of the machine and thread count.
#ifndef FLS3D_LABEL_SHARD_H_
#define FLS3D_LABEL_SHARD_H_

#include <string>

namespace fls3d {

struct Shard {
  int index = 0;  // 0 <= index < count
  int count = 1;  // >= 1; 1 = everything

  bool Contains(int triplet_index) const {
    return triplet_index % count == index;
  }
  std::string ToString() const;  // "i/N"
  bool Check(std::string* error) const;
};

// Parses "i/N" (decimal integers, 0 <= i < N). An empty text is shard 0/1.
// Errors quote the text and say what is wrong, e.g. "'3/2': shard index 3
// must be < the shard count 2".
bool ParseShard(const std::string& text, Shard* shard, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_LABEL_SHARD_H_
