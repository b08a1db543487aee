#include "io/pictures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "io/png_image.h"
#include "solver/bilinear_sampler.h"

namespace fls3d {
namespace {

cv::Mat ToMat(const Picture& picture) {
  cv::Mat mat(picture.rows, picture.cols, CV_8UC3);
  std::copy(picture.bgr.begin(), picture.bgr.end(), mat.data);
  return mat;
}

Picture FromMat(const cv::Mat& mat) {
  Picture picture;
  picture.rows = mat.rows;
  picture.cols = mat.cols;
  const cv::Mat c = mat.isContinuous() ? mat : mat.clone();
  picture.bgr.assign(c.data, c.data + static_cast<size_t>(c.rows) * c.cols * 3);
  return picture;
}

// A perceptually ordered blue-to-red map (a polynomial fit of Google's
// "turbo"), value t in [0, 1].
cv::Vec3b Turbo(double t) {
  t = std::min(std::max(t, 0.0), 1.0);
  const double r =
      0.13572138 +
      t * (4.61539260 +
           t * (-42.66032258 +
                t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g =
      0.09140261 +
      t * (2.19418839 +
           t * (4.84296658 +
                t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b =
      0.10667330 +
      t * (12.64194608 +
           t * (-60.58204836 +
                t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  auto byte = [](double v) {
    return static_cast<uint8_t>(
        std::lround(255.0 * std::min(std::max(v, 0.0), 1.0)));
  };
  return cv::Vec3b(byte(b), byte(g), byte(r));
}

std::string Format(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

const cv::Scalar kText(235, 235, 235);
const int kFont = cv::FONT_HERSHEY_SIMPLEX;

}  // namespace

Image FanView(const SonarModel& sonar, const Image& polar, int width_px) {
  const double r_max = sonar.geometry().range_max_m;
  const double r_min = sonar.geometry().range_min_m;
  const double a_min = sonar.min_azimuth_rad();
  const double a_max = sonar.max_azimuth_rad();
  // Extent of the fan in the sonar's x-y plane (x forward, y to the right).
  const double y_lo = r_max * std::sin(std::min(a_min, 0.0));
  const double y_hi = r_max * std::sin(std::max(a_max, 0.0));
  const double x_lo = r_min * std::min(std::cos(a_min), std::cos(a_max));
  const double x_hi = r_max;
  const double scale = width_px / (y_hi - y_lo);  // pixels per metre
  const int height_px =
      std::max(1, static_cast<int>(std::ceil((x_hi - x_lo) * scale)));
  Image fan(height_px, width_px, std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < height_px; ++v) {
    const double x = x_hi - (v + 0.5) / scale;
    for (int u = 0; u < width_px; ++u) {
      const double y = y_lo + (u + 0.5) / scale;
      const double r = std::hypot(x, y);
      const double a = std::atan2(y, x);
      if (r < r_min || r > r_max || a < a_min || a > a_max) continue;
      fan(v, u) = static_cast<float>(
          SampleBilinear(polar, sonar.RowOfRange(r), sonar.ColOfAzimuth(a)));
    }
  }
  return fan;
}

Picture GreyPicture(const Image& intensity) {
  cv::Mat mat(intensity.rows(), intensity.cols(), CV_8UC3);
  for (int i = 0; i < intensity.rows(); ++i) {
    for (int j = 0; j < intensity.cols(); ++j) {
      const float v = intensity(i, j);
      if (!std::isfinite(v)) {
        mat.at<cv::Vec3b>(i, j) = cv::Vec3b(40, 30, 25);
        continue;
      }
      const uint8_t g = static_cast<uint8_t>(
          std::lround(255.0 * std::min(std::max(double(v), 0.0), 1.0)));
      mat.at<cv::Vec3b>(i, j) = cv::Vec3b(g, g, g);
    }
  }
  return FromMat(mat);
}

Picture ColourPicture(const Image& values, double lo, double hi,
                      const std::string& unit) {
  const int bar_w = 16, margin = 8, label_w = 90;
  const int rows = std::max(values.rows(), 80);
  cv::Mat mat(rows, values.cols() + margin + bar_w + label_w, CV_8UC3,
              cv::Scalar(0, 0, 0));
  const double span = hi > lo ? hi - lo : 1.0;
  for (int i = 0; i < values.rows(); ++i) {
    for (int j = 0; j < values.cols(); ++j) {
      const float v = values(i, j);
      if (std::isfinite(v)) mat.at<cv::Vec3b>(i, j) = Turbo((v - lo) / span);
    }
  }
  const int x0 = values.cols() + margin;
  for (int i = 0; i < rows; ++i) {
    const cv::Vec3b c = Turbo(1.0 - static_cast<double>(i) / (rows - 1));
    for (int j = 0; j < bar_w; ++j) mat.at<cv::Vec3b>(i, x0 + j) = c;
  }
  cv::putText(mat, Format(hi) + " " + unit, cv::Point(x0 + bar_w + 4, 12),
              kFont, 0.4, kText, 1, cv::LINE_AA);
  cv::putText(mat, Format(lo) + " " + unit, cv::Point(x0 + bar_w + 4, rows - 4),
              kFont, 0.4, kText, 1, cv::LINE_AA);
  return FromMat(mat);
}

Picture Montage(const std::vector<Picture>& pictures,
                const std::vector<std::string>& titles) {
  const int title_h = 22, gap = 10;
  int rows = 0, cols = gap;
  for (const Picture& p : pictures) {
    rows = std::max(rows, p.rows);
    cols += p.cols + gap;
  }
  cv::Mat mat(rows + title_h + gap, cols, CV_8UC3, cv::Scalar(20, 20, 20));
  int x = gap;
  for (size_t k = 0; k < pictures.size(); ++k) {
    const cv::Mat m = ToMat(pictures[k]);
    m.copyTo(mat(cv::Rect(x, title_h, m.cols, m.rows)));
    if (k < titles.size()) {
      cv::putText(mat, titles[k], cv::Point(x, 15), kFont, 0.45, kText, 1,
                  cv::LINE_AA);
    }
    x += m.cols + gap;
  }
  return FromMat(mat);
}

namespace {

// The plot area inside a LinePlot picture and the data ranges it shows.
struct PlotFrame {
  static constexpr int kWidth = 720, kHeight = 480;
  static constexpr int kLeft = 90, kRight = 200, kTop = 50, kBottom = 60;
  static constexpr int kPlotWidth = kWidth - kLeft - kRight;
  static constexpr int kPlotHeight = kHeight - kTop - kBottom;
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;

  int px(double x) const {
    return kLeft + static_cast<int>(
                       std::lround((x - x_lo) / (x_hi - x_lo) * kPlotWidth));
  }
  int py(double y) const {
    return kTop + kPlotHeight -
           static_cast<int>(
               std::lround((y - y_lo) / (y_hi - y_lo) * kPlotHeight));
  }
};

// Ranges holding every point and horizontal line, y padded by 8 %.
PlotFrame FitPlotFrame(const std::vector<PlotSeries>& series,
                       const std::vector<PlotLine>& lines) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const PlotSeries& s : series) {
    for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      x_lo = std::min(x_lo, s.x[k]);
      x_hi = std::max(x_hi, s.x[k]);
      y_lo = std::min(y_lo, s.y[k]);
      y_hi = std::max(y_hi, s.y[k]);
    }
  }
  for (const PlotLine& l : lines) {
    y_lo = std::min(y_lo, l.y);
    y_hi = std::max(y_hi, l.y);
  }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  if (x_hi <= x_lo) x_hi = x_lo + 1;
  const double pad = (y_hi > y_lo ? y_hi - y_lo : 1.0) * 0.08;
  PlotFrame frame;
  frame.x_lo = x_lo;
  frame.x_hi = x_hi;
  frame.y_lo = y_lo - pad;
  frame.y_hi = y_hi + pad;
  return frame;
}

const cv::Scalar kBlack(0, 0, 0);

// Grid, tick labels, the frame and the y = 0 line.
void DrawPlotAxes(const PlotFrame& f, cv::Mat* mat) {
  constexpr int left = PlotFrame::kLeft, top = PlotFrame::kTop;
  constexpr int pw = PlotFrame::kPlotWidth, ph = PlotFrame::kPlotHeight;
  const cv::Scalar grid(225, 225, 225);
  for (int k = 0; k <= 6; ++k) {
    const double x = f.x_lo + (f.x_hi - f.x_lo) * k / 6.0;
    const double y = f.y_lo + (f.y_hi - f.y_lo) * k / 6.0;
    cv::line(*mat, {f.px(x), top}, {f.px(x), top + ph}, grid);
    cv::line(*mat, {left, f.py(y)}, {left + pw, f.py(y)}, grid);
    cv::putText(*mat, Format(x), {f.px(x) - 14, top + ph + 18}, kFont, 0.4,
                kBlack);
    cv::putText(*mat, Format(y), {8, f.py(y) + 4}, kFont, 0.4, kBlack);
  }
  cv::rectangle(*mat, {left, top}, {left + pw, top + ph}, kBlack);
  if (f.y_lo < 0 && f.y_hi > 0) {
    cv::line(*mat, {left, f.py(0)}, {left + pw, f.py(0)}, kBlack);
  }
}

// The legend right of the plot, one entry below the other.
class PlotLegend {
 public:
  explicit PlotLegend(cv::Mat* mat) : mat_(mat) {}
  void Add(const std::string& label, const cv::Scalar& colour, bool dashed) {
    const int x0 = PlotFrame::kLeft + PlotFrame::kPlotWidth + 12;
    if (dashed) {
      for (int x = x0; x < x0 + 24; x += 8) {
        cv::line(*mat_, {x, y_}, {x + 4, y_}, colour, 2);
      }
    } else {
      cv::line(*mat_, {x0, y_}, {x0 + 24, y_}, colour, 2);
    }
    cv::putText(*mat_, label, {x0 + 30, y_ + 4}, kFont, 0.4, kBlack);
    y_ += 18;
  }

 private:
  cv::Mat* mat_;
  int y_ = PlotFrame::kTop + 10;
};

}  // namespace

Picture LinePlot(const std::string& title, const std::string& x_label,
                 const std::string& y_label,
                 const std::vector<PlotSeries>& series,
                 const std::vector<PlotLine>& lines) {
  constexpr int left = PlotFrame::kLeft, pw = PlotFrame::kPlotWidth;
  cv::Mat mat(PlotFrame::kHeight, PlotFrame::kWidth, CV_8UC3,
              cv::Scalar(255, 255, 255));
  const PlotFrame f = FitPlotFrame(series, lines);
  DrawPlotAxes(f, &mat);
  const cv::Scalar palette[] = {{200, 80, 20},  {30, 30, 220},  {40, 160, 40},
                                {160, 40, 160}, {20, 140, 220}, {90, 90, 90}};
  PlotLegend legend(&mat);
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    const cv::Scalar colour = palette[k % 6];
    for (size_t i = 1; i < s.x.size() && i < s.y.size(); ++i) {
      if (s.dashed && i % 2 == 0) continue;
      cv::line(mat, {f.px(s.x[i - 1]), f.py(s.y[i - 1])},
               {f.px(s.x[i]), f.py(s.y[i])}, colour, 2, cv::LINE_AA);
    }
    legend.Add(s.label, colour, s.dashed);
  }
  for (size_t k = 0; k < lines.size(); ++k) {
    const cv::Scalar colour = palette[(series.size() + k) % 6];
    for (int x = left; x < left + pw; x += 10) {
      cv::line(mat, {x, f.py(lines[k].y)},
               {std::min(x + 5, left + pw), f.py(lines[k].y)}, colour, 1);
    }
    legend.Add(lines[k].label, colour, true);
  }
  cv::putText(mat, title, {left, 16}, kFont, 0.55, kBlack, 1, cv::LINE_AA);
  cv::putText(mat, x_label, {left + pw / 2 - 40, PlotFrame::kHeight - 15},
              kFont, 0.45, kBlack);
  cv::putText(mat, y_label, {8, PlotFrame::kTop - 8}, kFont, 0.4, kBlack);
  return FromMat(mat);
}

bool WritePicture(const std::string& path, const Picture& picture,
                  std::string* error) {
  if (picture.rows <= 0 || picture.cols <= 0 ||
      picture.bgr.size() !=
          static_cast<size_t>(picture.rows) * picture.cols * 3) {
    if (error != nullptr) *error = path + ": picture has inconsistent size";
    return false;
  }
  std::string why;
  if (!WritePngRgb(path, picture.rows, picture.cols, picture.bgr, &why)) {
    if (error != nullptr) *error = why;
    return false;
  }
  return true;
}

}  // namespace fls3d
