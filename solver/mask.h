// A per-pixel 0/1 mask in row-major order that carries its shape: the
// pixels to solve, the pixels solved, the pixels a source saw. A bare byte
// vector lost the shape, so every reader had to be handed rows and cols
// again and could not check them.
#ifndef FLS3D_SOLVER_MASK_H_
#define FLS3D_SOLVER_MASK_H_

#include <glog/logging.h>

#include <cstdint>
#include <vector>

namespace fls3d {

class Mask {
 public:
  Mask() = default;
  Mask(int rows, int cols, uint8_t value = 0)
      : rows_(rows),
        cols_(cols),
        data_(static_cast<size_t>(rows) * cols, value) {
    CHECK_GE(rows, 0);
    CHECK_GE(cols, 0);
  }
  // Adopts row-major `values` (rows * cols of them).
  Mask(int rows, int cols, std::vector<uint8_t> values)
      : rows_(rows), cols_(cols), data_(std::move(values)) {
    CHECK_GE(rows, 0);
    CHECK_GE(cols, 0);
    CHECK_EQ(data_.size(), static_cast<size_t>(rows) * cols);
  }

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  bool empty() const { return data_.empty(); }
  size_t size() const { return data_.size(); }
  bool SameShape(int rows, int cols) const {
    return rows_ == rows && cols_ == cols;
  }

  // By row-major pixel index p = row * cols + col.
  uint8_t& operator[](size_t p) { return data_[p]; }
  uint8_t operator[](size_t p) const { return data_[p]; }
  uint8_t& operator()(int row, int col) {
    return data_[static_cast<size_t>(row) * cols_ + col];
  }
  uint8_t operator()(int row, int col) const {
    return data_[static_cast<size_t>(row) * cols_ + col];
  }
  uint8_t* data() { return data_.data(); }
  const uint8_t* data() const { return data_.data(); }
  const std::vector<uint8_t>& values() const { return data_; }

  // The number of non-zero pixels.
  size_t Count() const {
    size_t count = 0;
    for (const uint8_t v : data_) count += v != 0;
    return count;
  }

  bool operator==(const Mask& other) const {
    return rows_ == other.rows_ && cols_ == other.cols_ && data_ == other.data_;
  }
  bool operator!=(const Mask& other) const { return !(*this == other); }

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<uint8_t> data_;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MASK_H_
