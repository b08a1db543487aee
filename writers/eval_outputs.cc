#include "writers/eval_outputs.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/atomic_file.h"
#include "io/csv_table.h"

namespace fls3d {
namespace {

// Nine significant digits: enough for the f4 maps' precision, short to read.
std::string Number(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", v);
  return buffer;
}

// A count as an integer in JSON, a metric as a number (NaN -> null).
nlohmann::ordered_json JsonValue(const std::string& name, double v) {
  if (name.rfind("num_", 0) == 0 && std::isfinite(v)) {
    return static_cast<long long>(std::llround(v));
  }
  if (!std::isfinite(v)) return nullptr;
  return v;
}

std::string Fixed(double v, int digits) {
  if (std::isnan(v)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

// The Table II columns of the Markdown table: metric name, header, scale
// (f-scores and coverage as percentages), digits.
struct MarkdownColumn {
  std::string metric;
  std::string header;
  double scale;
  int digits;
};

std::vector<MarkdownColumn> MarkdownColumns(const FrameMetrics& any) {
  std::vector<MarkdownColumn> columns = {
      {"mae_rad", "MAE [rad]", 1.0, 4},
      {"chamfer", "CD (ν = 500) [m²]", 1.0, 3}};
  for (const FScore& f : any.cloud.fscores) {
    const std::string tau = ThresholdLabel(f.threshold_m);
    columns.push_back({"fscore_" + tau,
                       "f-score < " + tau.substr(0, tau.size() - 2) + " mm [%]",
                       100.0, 2});
  }
  columns.push_back({"coverage", "coverage [%]", 100.0, 1});
  // The two halves of the CD (ν times each direction's mean squared
  // distance) and of each f-score, so accuracy and completeness show apart.
  const double nu = any.cloud.chamfer_scale;
  columns.push_back({"accuracy_m2", "CD pred→truth", nu, 3});
  columns.push_back({"completeness_m2", "CD truth→pred", nu, 3});
  for (const FScore& f : any.cloud.fscores) {
    const std::string tau = ThresholdLabel(f.threshold_m);
    const std::string mm = tau.substr(0, tau.size() - 2) + " mm [%]";
    columns.push_back({"precision_" + tau, "precision < " + mm, 100.0, 2});
    columns.push_back({"recall_" + tau, "recall < " + mm, 100.0, 2});
  }
  return columns;
}

// The sentence eval.md opens with: which cloud the point-cloud metrics
// compared the predictions with.
std::string GroundTruthSentence(CloudTruth truth) {
  if (truth == CloudTruth::kSurface) {
    return "Point-cloud ground truth: the dense sensed surface "
           "(surface/NAME.ply, the paper's \"entire sensible region\"), "
           "as Table II measures it.\n\n";
  }
  return "Point-cloud ground truth: the pixel grid of elevation/NAME.npy (no "
         "surface/NAME.ply). A grid point lies about one beam width from its "
         "azimuth neighbours, so CD and f-score here are NOT comparable with "
         "the paper's Table II; simulate the sequence again to get the dense "
         "surface.\n\n";
}

}  // namespace

std::string EvalFramesCsv(const std::vector<FrameMetrics>& frames) {
  std::ostringstream csv;
  csv << "frame";
  if (!frames.empty()) {
    for (const auto& [name, value] : MetricValues(frames[0]))
      csv << "," << name;
  }
  csv << "\n";
  for (const FrameMetrics& f : frames) {
    csv << csv::CsvField(f.frame);
    for (const auto& [name, value] : MetricValues(f))
      csv << "," << Number(value);
    csv << "\n";
  }
  return csv.str();
}

std::string EvalSummaryCsv(const std::vector<MetricAggregate>& aggregate) {
  std::ostringstream csv;
  csv << "statistic";
  for (const MetricAggregate& a : aggregate) csv << "," << a.name;
  csv << "\nmean";
  for (const MetricAggregate& a : aggregate) csv << "," << Number(a.mean);
  csv << "\nmedian";
  for (const MetricAggregate& a : aggregate) csv << "," << Number(a.median);
  csv << "\ncount";
  for (const MetricAggregate& a : aggregate) csv << "," << a.count;
  csv << "\n";
  return csv.str();
}

std::string EvalJson(const EvalProvenance& provenance,
                     const EvalOptions& options,
                     const std::vector<FrameMetrics>& frames,
                     const std::vector<MetricAggregate>& aggregate) {
  nlohmann::ordered_json j;
  j["dataset"] = provenance.dataset;
  j["predictions"] = provenance.predictions;
  j["units"] = {{"mae", "rad (Eq. 18 with beta = 1)"},
                {"chamfer", "m^2 (Eq. 19: nu times mean squared distance)"},
                {"fscore", "fraction in [0, 1]"}};
  j["options"] = {{"chamfer_scale", options.cloud.chamfer_scale},
                  {"fscore_thresholds_m", options.cloud.fscore_thresholds_m},
                  {"surface_spacing_m", options.surface_spacing_m}};
  j["cloud_truth"] =
      frames.empty()
          ? nullptr
          : nlohmann::ordered_json(CloudTruthName(frames[0].cloud_truth));
  j["num_frames"] = frames.size();
  nlohmann::ordered_json per_frame = nlohmann::ordered_json::array();
  for (const FrameMetrics& f : frames) {
    nlohmann::ordered_json row;
    row["frame"] = f.frame;
    row["cloud_truth"] = CloudTruthName(f.cloud_truth);
    for (const auto& [name, value] : MetricValues(f)) {
      row[name] = JsonValue(name, value);
    }
    per_frame.push_back(row);
  }
  j["frames"] = per_frame;
  nlohmann::ordered_json summary = nlohmann::ordered_json::object();
  for (const MetricAggregate& a : aggregate) {
    summary[a.name] = {{"mean", JsonValue("", a.mean)},
                       {"median", JsonValue("", a.median)},
                       {"count", a.count}};
  }
  j["aggregate"] = summary;
  return j.dump(2) + "\n";
}

std::string EvalMarkdown(const std::vector<FrameMetrics>& frames,
                         const std::vector<MetricAggregate>& aggregate) {
  if (frames.empty()) return "No frames.\n";
  const std::vector<MarkdownColumn> columns = MarkdownColumns(frames[0]);
  std::ostringstream md;
  md << GroundTruthSentence(frames[0].cloud_truth);
  md << "| frame |";
  for (const MarkdownColumn& c : columns) md << " " << c.header << " |";
  md << "\n|---|";
  for (size_t k = 0; k < columns.size(); ++k) md << "---|";
  md << "\n";
  for (const FrameMetrics& f : frames) {
    std::map<std::string, double> values;
    for (const auto& [name, value] : MetricValues(f)) values[name] = value;
    md << "| " << f.frame << " |";
    for (const MarkdownColumn& c : columns) {
      md << " " << Fixed(c.scale * values.at(c.metric), c.digits) << " |";
    }
    md << "\n";
  }
  std::map<std::string, const MetricAggregate*> by_name;
  for (const MetricAggregate& a : aggregate) by_name[a.name] = &a;
  for (const char* statistic : {"mean", "median"}) {
    md << "| **" << statistic << "** |";
    for (const MarkdownColumn& c : columns) {
      const MetricAggregate& a = *by_name.at(c.metric);
      const double v = std::string(statistic) == "mean" ? a.mean : a.median;
      md << " " << Fixed(c.scale * v, c.digits) << " |";
    }
    md << "\n";
  }
  return md.str();
}

bool WriteEvalOutputs(const std::string& folder,
                      const EvalProvenance& provenance,
                      const EvalOptions& options,
                      const std::vector<FrameMetrics>& frames,
                      std::string* error) {
  const std::vector<MetricAggregate> aggregate = AggregateMetrics(frames);
  AtomicFileGroup group;  // all four, or none (an old set stays whole)
  return WriteFileAtomically(JoinPath(folder, "eval_frames.csv"),
                             EvalFramesCsv(frames), error) &&
         WriteFileAtomically(JoinPath(folder, "eval_summary.csv"),
                             EvalSummaryCsv(aggregate), error) &&
         WriteFileAtomically(JoinPath(folder, "eval.json"),
                             EvalJson(provenance, options, frames, aggregate),
                             error) &&
         WriteFileAtomically(JoinPath(folder, "eval.md"),
                             EvalMarkdown(frames, aggregate), error) &&
         group.Commit(error);
}

}  // namespace fls3d
