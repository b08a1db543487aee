#include "distill/torch_warp.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fls3d {
namespace {

// Checks that `t` is (N, 1, rows, cols) and names it in the error.
void CheckImageShape(const torch::Tensor& t, const char* name, int rows,
                     int cols) {
  TORCH_CHECK(t.defined() && t.dim() == 4 && t.size(1) == 1 &&
                  t.size(2) == rows && t.size(3) == cols,
              name, " must be (N, 1, ", rows, ", ", cols, "), got ",
              t.defined() ? t.sizes() : c10::IntArrayRef{});
  TORCH_CHECK(t.is_floating_point(), name, " must be a floating tensor");
}

}  // namespace

TorchSonarWarp::TorchSonarWarp(const SonarModel& sonar)
    : rows_(sonar.rows()),
      cols_(sonar.cols()),
      range_min_m_(sonar.geometry().range_min_m),
      range_step_m_(sonar.range_resolution_m()),
      max_elevation_rad_(sonar.max_elevation_rad()) {
  const auto options = torch::TensorOptions().dtype(torch::kDouble);
  range_of_row_ = torch::empty({rows_}, options);
  beam_rad_ = torch::empty({cols_}, options);
  auto range = range_of_row_.accessor<double, 1>();
  auto beam = beam_rad_.accessor<double, 1>();
  for (int i = 0; i < rows_; ++i) {
    range[i] = sonar.RangeOfRow(static_cast<double>(i));
  }
  // AzimuthOfCol at a column centre is the beam table's value (uniform or
  // from beam_angles_deg).
  for (int j = 0; j < cols_; ++j) {
    beam[j] = sonar.AzimuthOfCol(static_cast<double>(j));
  }
}

TorchWarpCoordinates TorchSonarWarp::Project(
    const torch::Tensor& elevation_rad, const torch::Tensor& rotation,
    const torch::Tensor& translation) const {
  CheckImageShape(elevation_rad, "elevation_rad", rows_, cols_);
  const int64_t n = elevation_rad.size(0);
  TORCH_CHECK(rotation.dim() == 3 && rotation.size(0) == n &&
                  rotation.size(1) == 3 && rotation.size(2) == 3,
              "rotation must be (", n, ", 3, 3), got ", rotation.sizes());
  TORCH_CHECK(translation.dim() == 2 && translation.size(0) == n &&
                  translation.size(1) == 3,
              "translation must be (", n, ", 3), got ", translation.sizes());
  const auto options = elevation_rad.options();
  const torch::Tensor r = rotation.to(options).reshape({n, 3, 3, 1, 1, 1});
  const torch::Tensor t = translation.to(options).reshape({n, 3, 1, 1, 1});
  const torch::Tensor range_t = range_of_row_.to(options).view({1, 1, -1, 1});
  const torch::Tensor beams = beam_rad_.to(options);
  const torch::Tensor azimuth_t = beams.view({1, 1, 1, -1});

  // Eq. 3 in the target frame, (N, 1, H, W) per coordinate [m].
  const torch::Tensor cos_phi = torch::cos(elevation_rad);
  const torch::Tensor x_t = range_t * cos_phi * torch::cos(azimuth_t);
  const torch::Tensor y_t = range_t * cos_phi * torch::sin(azimuth_t);
  const torch::Tensor z_t = range_t * torch::sin(elevation_rad);
  // p_s = R p_t + t (source_from_target); row k of R, r[:, k], broadcasts
  // its entries as (N, 1, 1, 1) against the (N, 1, H, W) coordinates.
  torch::Tensor p_s[3];
  for (int k = 0; k < 3; ++k) {
    const torch::Tensor r_k = r.select(1, k);
    p_s[k] = r_k.select(1, 0) * x_t + r_k.select(1, 1) * y_t +
             r_k.select(1, 2) * z_t + t.select(1, k);
  }
  const torch::Tensor& x_s = p_s[0];
  const torch::Tensor& y_s = p_s[1];
  const torch::Tensor& z_s = p_s[2];

  // PolarFromPoint, then RowOfRange and ColOfAzimuth.
  TorchWarpCoordinates out;
  const torch::Tensor rho2 = x_s * x_s + y_s * y_s;
  const torch::Tensor range_s = torch::sqrt(rho2 + z_s * z_s);
  const torch::Tensor azimuth_s = torch::atan2(y_s, x_s);
  out.elevation_rad = torch::atan2(z_s, torch::sqrt(rho2));
  out.row = (range_s - range_min_m_) / range_step_m_ - 0.5;
  // The segment [θ_j, θ_j+1] of the beam table: j is the last beam centre
  // <= θ (upper_bound - 1), clamped to the inner segments so that the outer
  // ones extrapolate beyond the table.
  const torch::Tensor segment =
      (torch::searchsorted(beams, azimuth_s.detach(), /*out_int32=*/false,
                           /*right=*/true) -
       1)
          .clamp(0, cols_ - 2);
  const torch::Tensor a0 = beams.index({segment});
  const torch::Tensor a1 = beams.index({segment + 1});
  out.col = segment.to(options) + (azimuth_s - a0) / (a1 - a0);

  {
    torch::NoGradGuard no_grad;
    const torch::Tensor in_image = (out.row >= -0.5) &
                                   (out.row <= rows_ - 0.5) &
                                   (out.col >= -0.5) & (out.col <= cols_ - 0.5);
    out.inside = ((x_s > 0.0) & in_image &
                  (torch::abs(out.elevation_rad) <= max_elevation_rad_))
                     .to(options.dtype());
  }
  return out;
}

TorchWarpResult TorchSonarWarp::Warp(const torch::Tensor& elevation_rad,
                                     const torch::Tensor& source,
                                     const torch::Tensor& rotation,
                                     const torch::Tensor& translation) const {
  const TorchWarpCoordinates w = Project(elevation_rad, rotation, translation);
  CheckImageShape(source, "source", rows_, cols_);
  TORCH_CHECK(source.size(0) == elevation_rad.size(0), "source has ",
              source.size(0), " images, elevation_rad ", elevation_rad.size(0));
  // grid_sample with align_corners = true maps -1 and +1 to the centres of
  // the outer pixels, so integer coordinates are pixel centres as in
  // SampleBilinear; border padding clamps to [0, H-1] x [0, W-1] as it does.
  const torch::Tensor x = w.col * (2.0 / (cols_ - 1)) - 1.0;  // (N, 1, H, W)
  const torch::Tensor y = w.row * (2.0 / (rows_ - 1)) - 1.0;
  const torch::Tensor grid =
      torch::stack({x.squeeze(1), y.squeeze(1)}, /*dim=*/-1)  // (N, H, W, 2)
          .to(source.scalar_type());
  namespace F = torch::nn::functional;
  TorchWarpResult out;
  out.image = F::grid_sample(source, grid,
                             F::GridSampleFuncOptions()
                                 .mode(torch::kBilinear)
                                 .padding_mode(torch::kBorder)
                                 .align_corners(true));
  out.inside = w.inside.to(source.scalar_type());
  return out;
}

void MotionTensors(const std::vector<Rigid3d>& source_from_target,
                   torch::Tensor* rotation, torch::Tensor* translation) {
  const int64_t n = static_cast<int64_t>(source_from_target.size());
  *rotation = torch::empty({n, 3, 3}, torch::kFloat);
  *translation = torch::empty({n, 3}, torch::kFloat);
  auto r = rotation->accessor<float, 3>();
  auto t = translation->accessor<float, 2>();
  for (int64_t k = 0; k < n; ++k) {
    // As InverseWarp: the quaternion is normalized before use.
    const Eigen::Matrix3d m =
        source_from_target[k].rotation.normalized().toRotationMatrix();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) r[k][a][b] = static_cast<float>(m(a, b));
      t[k][a] = static_cast<float>(source_from_target[k].translation(a));
    }
  }
}

}  // namespace fls3d
