// triplets.csv (FORMAT.md): header `target,prev,next`, then frame names.
#ifndef FLS3D_IO_TRIPLETS_CSV_H_
#define FLS3D_IO_TRIPLETS_CSV_H_

#include <string>
#include <vector>

#include "io/frames_csv.h"

namespace fls3d {

struct Triplet {
  std::string target;
  std::string prev;  // first source
  std::string next;  // second source
};

// Every name must be a frame of `frames`; errors name file, line and the
// unknown name; a target listed twice is an error.
bool ReadTripletsCsv(const std::string& path,
                     const std::vector<FramePose>& frames,
                     std::vector<Triplet>* triplets, std::string* error);
bool WriteTripletsCsv(const std::string& path,
                      const std::vector<Triplet>& triplets, std::string* error);
// FORMAT.md's default: every frame with a neighbour on both sides in
// frames.csv order forms (frame, previous, next).
std::vector<Triplet> DefaultTriplets(const std::vector<FramePose>& frames);

}  // namespace fls3d

#endif  // FLS3D_IO_TRIPLETS_CSV_H_
