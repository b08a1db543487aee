// The diagnosis' verdict on one frame (elevation_diagnosis.h): does the
// data determine its elevation map?
#ifndef FLS3D_SOLVER_FRAME_VERDICT_H_
#define FLS3D_SOLVER_FRAME_VERDICT_H_

#include <string>

namespace fls3d {

enum class FrameVerdict {
  kDegenerate,   // the motion does not reveal elevation
  kWeak,         // it does, over part of the frame
  kEffective,    // it does
  kUnexplained,  // the photometric model does not fit the frame
                 // (VerdictWithFit, photometric_fit.h)
};

// "degenerate", "weak", "effective", "unexplained": the names of
// NAME.diagnosis.json and the command's output.
const char* ToString(FrameVerdict verdict);
// False, naming the bad value and the valid ones, for any other name.
bool FrameVerdictFromString(const std::string& name, FrameVerdict* verdict,
                            std::string* error);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_FRAME_VERDICT_H_
