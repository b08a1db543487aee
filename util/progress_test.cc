#include "util/progress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace fls3d {
namespace {

TEST(ProgressTest, FormatsDurations) {
  EXPECT_EQ(FormatDuration(0.4), "0s");
  EXPECT_EQ(FormatDuration(42.0), "42s");
  EXPECT_EQ(FormatDuration(543.0), "9m03s");
  EXPECT_EQ(FormatDuration(3725.0), "1h02m");
  EXPECT_EQ(FormatDuration(-1.0), "?");
  EXPECT_EQ(FormatDuration(INFINITY), "?");
}

TEST(ProgressTest, RateAndEtaCountOnlyThisRunsFrames) {
  // 10 of 30 finished, 4 of them by an earlier run: 6 frames in 12 s.
  EXPECT_EQ(ProgressText("label", 10, 1, 4, 30, 12.0),
            "[label] 10/30 frames (1 failed), 4 from an earlier run, 0.50 "
            "frames/s, ETA 40s");
  EXPECT_EQ(ProgressText("label", 0, 0, 0, 8, 1.0),
            "[label] 0/8 frames, ETA ?");
  EXPECT_EQ(ProgressText("label", 8, 0, 0, 8, 4.0),
            "[label] 8/8 frames, 2.00 frames/s, 4s");
}

TEST(ProgressTest, TerminalRedrawsOneLineAndLogsArePeriodic) {
  std::ostringstream tty;
  FrameProgress on_tty("label", &tty, true, 10.0);
  on_tty.Update(1, 0, 0, 4, 1.0);
  on_tty.Update(2, 0, 0, 4, 2.0);
  on_tty.Finish(4, 0, 0, 4, 4.0);
  EXPECT_EQ(tty.str(),
            "\r[label] 1/4 frames, 1.00 frames/s, ETA 3s\033[K"
            "\r[label] 2/4 frames, 1.00 frames/s, ETA 2s\033[K"
            "\r[label] 4/4 frames, 1.00 frames/s, 4s\033[K\n");

  std::ostringstream log;
  FrameProgress to_log("label", &log, false, 10.0);
  to_log.Update(1, 0, 0, 40, 1.0);   // the first one is shown
  to_log.Update(2, 0, 0, 40, 5.0);   // too soon
  to_log.Update(3, 0, 0, 40, 11.5);  // 10.5 s later
  to_log.Finish(40, 0, 0, 40, 20.0);
  EXPECT_EQ(log.str(),
            "[label] 1/40 frames, 1.00 frames/s, ETA 39s\n"
            "[label] 3/40 frames, 0.26 frames/s, ETA 2m22s\n"
            "[label] 40/40 frames, 2.00 frames/s, 20s\n");
  EXPECT_EQ(log.str().find('\r'), std::string::npos);
}

}  // namespace
}  // namespace fls3d
