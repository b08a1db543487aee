// Wall-clock durations for reports and progress: a steady clock, so that a
// clock change during a run cannot make a duration negative.
#ifndef FLS3D_UTIL_TIMER_H_
#define FLS3D_UTIL_TIMER_H_

#include <chrono>

namespace fls3d {

// Seconds from `start` to now.
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// Seconds since construction (or the last Restart).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void Restart() { start_ = std::chrono::steady_clock::now(); }
  double ElapsedSeconds() const { return SecondsSince(start_); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace fls3d

#endif  // FLS3D_UTIL_TIMER_H_
