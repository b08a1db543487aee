// Pictures for people (not data): fan-shaped Cartesian views of polar
// images, colour-mapped elevation maps with a scale bar, and line plots.
// Data outputs are .npy/.json/.csv; these PNGs are only for looking at.
#ifndef FLS3D_IO_PICTURES_H_
#define FLS3D_IO_PICTURES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "solver/image.h"
#include "solver/sonar_model.h"

namespace fls3d {

// An 8-bit BGR picture (OpenCV channel order), row-major, interleaved.
struct Picture {
  int rows = 0;
  int cols = 0;
  std::vector<uint8_t> bgr;  // rows * cols * 3
};

// The fan (Cartesian, top-down) view of a polar image: x forward up the
// picture, y (positive azimuth) to the right, `width_px` wide; each picture
// pixel samples the polar image with the shared bilinear sampler. Pixels
// outside the fan are NaN.
Image FanView(const SonarModel& sonar, const Image& polar, int width_px);

// Grey picture of intensities in [0, 1] (NaN drawn dark blue-grey).
Picture GreyPicture(const Image& intensity);
// Colour-mapped picture of values in [lo, hi] (turbo-like map, NaN drawn
// black), with a vertical scale bar labelled with lo, hi and `unit` on the
// right.
Picture ColourPicture(const Image& values, double lo, double hi,
                      const std::string& unit);
// Pictures side by side with a title above each.
Picture Montage(const std::vector<Picture>& pictures,
                const std::vector<std::string>& titles);

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  bool dashed = false;
};
struct PlotLine {  // a horizontal reference line, e.g. a resolution
  std::string label;
  double y = 0.0;
};
// A line plot in the manner of the paper's Fig. 4, with axes, ticks, a legend
// and horizontal reference lines.
Picture LinePlot(const std::string& title, const std::string& x_label,
                 const std::string& y_label,
                 const std::vector<PlotSeries>& series,
                 const std::vector<PlotLine>& lines);

bool WritePicture(const std::string& path, const Picture& picture,
                  std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_PICTURES_H_
