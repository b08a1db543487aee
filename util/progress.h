// Progress of a run over frames (`fls3d label`'s workers): on a terminal, one
// line redrawn in place
// ("[label] 12/300 frames (1 failed), 0.53 frames/s, ETA 9m03s"); elsewhere
// (a log file, a Slurm job's output) the same text as a plain line at most
// every `log_interval_s`, and always at the end. Rates and ETAs count only the
// frames labelled by this run, not those a resumed run found finished.
#ifndef FLS3D_UTIL_PROGRESS_H_
#define FLS3D_UTIL_PROGRESS_H_

#include <ostream>
#include <string>

namespace fls3d {

// "9m03s", "1h02m", "42s"; "?" when unknown (negative or not finite).
std::string FormatDuration(double seconds);

// The progress text without decoration, after "[tag] ". `done` counts every
// finished frame of the run's `total` (`resumed` of them were found finished
// at the start), `failed` those that failed; `elapsed_s` is the time since
// the start.
std::string ProgressText(const std::string& tag, int done, int failed,
                         int resumed, int total, double elapsed_s);

class FrameProgress {
 public:
  // `out` must outlive this object; `tag` names the run ("label").
  FrameProgress(std::string tag, std::ostream* out, bool terminal,
                double log_interval_s);

  // Shows the state at `elapsed_s` (redraws on a terminal; a log line when
  // log_interval_s has passed since the last one).
  void Update(int done, int failed, int resumed, int total, double elapsed_s);
  // The final state, always shown, ending the line.
  void Finish(int done, int failed, int resumed, int total, double elapsed_s);

 private:
  std::string tag_;
  std::ostream* out_;
  bool terminal_;
  double log_interval_s_;
  double last_log_s_ = -1.0;
};

}  // namespace fls3d

#endif  // FLS3D_UTIL_PROGRESS_H_
