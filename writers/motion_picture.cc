#include "writers/motion_picture.h"

#include <algorithm>
#include <string>

#include "solver/motion_block.h"

namespace fls3d {
namespace {

// Source s's plot: correction, its σ band and the truth, per prior σ.
Picture SourcePlot(const std::string& title, const MotionVector& correction,
                   const SourceMotionPosterior& posterior,
                   const MotionVector* truth) {
  PlotSeries refined{"refined", {}, {}, false};
  PlotSeries upper{"refined + sigma", {}, {}, true};
  PlotSeries lower{"refined - sigma", {}, {}, true};
  PlotSeries actual{"true", {}, {}, false};
  for (int k = 0; k < 6; ++k) {
    const double sigma = posterior.prior_sigma[k];
    refined.x.push_back(k);
    refined.y.push_back(correction[k] / sigma);
    upper.x.push_back(k);
    upper.y.push_back((correction[k] + posterior.posterior_sigma[k]) / sigma);
    lower.x.push_back(k);
    lower.y.push_back((correction[k] - posterior.posterior_sigma[k]) / sigma);
    if (truth != nullptr) {
      actual.x.push_back(k);
      actual.y.push_back((*truth)[k] / sigma);
    }
  }
  std::vector<PlotSeries> series = {refined, upper, lower};
  if (truth != nullptr) series.push_back(actual);
  return LinePlot(title, "0..5 = wx wy wz tx ty tz",
                  "minus navigation, / prior sigma", series,
                  {PlotLine{"navigation", 0.0}});
}

}  // namespace

Picture MotionCorrectionPicture(
    const ElevationSolution& solution,
    const std::vector<MotionVector>* true_correction) {
  std::vector<Picture> plots;
  std::vector<std::string> titles;
  const size_t num_sources = std::min(solution.motion_correction.size(),
                                      solution.motion_posterior.size());
  for (size_t s = 0; s < num_sources; ++s) {
    const bool known =
        true_correction != nullptr && s < true_correction->size();
    const std::string name = s == 0 ? "prev" : s == 1 ? "next" : "source";
    plots.push_back(SourcePlot(name + ": motion correction",
                               solution.motion_correction[s],
                               solution.motion_posterior[s],
                               known ? &(*true_correction)[s] : nullptr));
    titles.push_back(name);
  }
  return Montage(plots, titles);
}

}  // namespace fls3d
