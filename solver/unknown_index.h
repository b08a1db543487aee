// Which image pixels are unknowns of a per-frame problem, and the order of
// those unknowns: the one map between the image (row-major pixels) and the
// parameter vector φ that the solver, the objective, the diagnosis and the
// noise model share.
#ifndef FLS3D_SOLVER_UNKNOWN_INDEX_H_
#define FLS3D_SOLVER_UNKNOWN_INDEX_H_

#include <glog/logging.h>

#include <cstddef>
#include <vector>

namespace fls3d {

class UnknownIndex {
 public:
  UnknownIndex() = default;
  // A rows x cols image with no unknown yet.
  UnknownIndex(int rows, int cols)
      : rows_(rows),
        cols_(cols),
        unknown_of_(static_cast<size_t>(rows) * cols, kNotSolved) {
    CHECK_GE(rows, 0);
    CHECK_GE(cols, 0);
  }

  static constexpr int kNotSolved = -1;

  // Makes row-major `pixel` the next unknown (once per pixel); returns its
  // index.
  int Add(size_t pixel) {
    CHECK_LT(pixel, unknown_of_.size());
    CHECK_EQ(unknown_of_[pixel], kNotSolved) << "pixel " << pixel;
    unknown_of_[pixel] = static_cast<int>(pixel_of_.size());
    pixel_of_.push_back(pixel);
    return unknown_of_[pixel];
  }

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  // Image pixels (rows x cols).
  size_t size() const { return unknown_of_.size(); }
  int num_unknowns() const { return static_cast<int>(pixel_of_.size()); }

  // The unknown of a row-major pixel, or kNotSolved.
  int operator[](size_t pixel) const { return unknown_of_[pixel]; }
  int at(int row, int col) const {
    return unknown_of_[static_cast<size_t>(row) * cols_ + col];
  }
  // The row-major pixel of an unknown, and its row and column.
  size_t pixel(int unknown) const { return pixel_of_[unknown]; }
  int row(int unknown) const {
    return static_cast<int>(pixel_of_[unknown] / cols_);
  }
  int col(int unknown) const {
    return static_cast<int>(pixel_of_[unknown] % cols_);
  }

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<int> unknown_of_;   // per pixel
  std::vector<size_t> pixel_of_;  // per unknown
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_UNKNOWN_INDEX_H_
