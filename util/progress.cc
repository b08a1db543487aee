#include "util/progress.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace fls3d {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s < 60) {
    std::snprintf(text, sizeof(text), "%lds", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  }
  return text;
}

std::string ProgressText(const std::string& tag, int done, int failed,
                         int resumed, int total, double elapsed_s) {
  std::ostringstream s;
  s << "[" << tag << "] " << done << "/" << total << " frames";
  if (failed > 0) s << " (" << failed << " failed)";
  if (resumed > 0) s << ", " << resumed << " from an earlier run";
  const int labelled = done - resumed;
  char rate[32];
  if (labelled > 0 && elapsed_s > 0.0) {
    const double per_s = labelled / elapsed_s;
    std::snprintf(rate, sizeof(rate), "%.2f", per_s);
    s << ", " << rate << " frames/s";
    if (done < total) s << ", ETA " << FormatDuration((total - done) / per_s);
  } else if (done < total) {
    s << ", ETA ?";
  }
  if (done == total) s << ", " << FormatDuration(elapsed_s);
  return s.str();
}

FrameProgress::FrameProgress(std::string tag, std::ostream* out, bool terminal,
                             double log_interval_s)
    : tag_(std::move(tag)),
      out_(out),
      terminal_(terminal),
      log_interval_s_(log_interval_s) {}

void FrameProgress::Update(int done, int failed, int resumed, int total,
                           double elapsed_s) {
  const std::string text =
      ProgressText(tag_, done, failed, resumed, total, elapsed_s);
  if (terminal_) {
    // Carriage return, then erase to the end of the line (ANSI EL).
    *out_ << "\r" << text << "\033[K" << std::flush;
    return;
  }
  if (last_log_s_ >= 0.0 && elapsed_s - last_log_s_ < log_interval_s_) return;
  last_log_s_ = elapsed_s;
  *out_ << text << std::endl;
}

void FrameProgress::Finish(int done, int failed, int resumed, int total,
                           double elapsed_s) {
  const std::string text =
      ProgressText(tag_, done, failed, resumed, total, elapsed_s);
  if (terminal_) {
    *out_ << "\r" << text << "\033[K" << std::endl;
  } else {
    *out_ << text << std::endl;
  }
}

}  // namespace fls3d
