// A single-channel float image in row-major order, the one image type of
// solver/ (io/ converts PNG files into it; solver/ never sees OpenCV).
#ifndef FLS3D_SOLVER_IMAGE_H_
#define FLS3D_SOLVER_IMAGE_H_

#include <glog/logging.h>

#include <vector>

namespace fls3d {

class Image {
 public:
  Image() = default;
  Image(int rows, int cols, float value = 0.0f)
      : rows_(rows),
        cols_(cols),
        data_(static_cast<size_t>(rows) * cols, value) {
    CHECK_GE(rows, 0);
    CHECK_GE(cols, 0);
  }

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  bool empty() const { return data_.empty(); }
  size_t size() const { return data_.size(); }

  float& operator()(int row, int col) {
    return data_[static_cast<size_t>(row) * cols_ + col];
  }
  float operator()(int row, int col) const {
    return data_[static_cast<size_t>(row) * cols_ + col];
  }
  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }
  const std::vector<float>& values() const { return data_; }

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<float> data_;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_IMAGE_H_
