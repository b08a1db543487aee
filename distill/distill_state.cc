#include "distill/distill_state.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "io/atomic_file.h"

namespace fls3d {
namespace {

using Json = nlohmann::json;

std::string Number(double value) {
  if (value < 0.0) return "";
  std::ostringstream out;
  out.precision(9);
  out << value;
  return out.str();
}

}  // namespace

bool WriteDistillState(const std::string& path, const DistillState& state,
                       std::string* error) {
  Json history = Json::array();
  for (const EpochRecord& r : state.history) {
    history.push_back({{"epoch", r.epoch},
                       {"phase", r.phase},
                       {"train_loss", r.train_loss},
                       {"val_mae_label_rad", r.val_mae_label_rad},
                       {"val_mae_truth_rad", r.val_mae_truth_rad},
                       {"seconds", r.seconds}});
  }
  const Json json = {{"fingerprint", state.fingerprint},
                     {"epochs_done", state.epochs_done},
                     {"best_epoch", state.best_epoch},
                     {"best_score", state.best_score},
                     {"optimizer_phase", state.optimizer_phase},
                     {"history", history}};
  return WriteFileAtomically(path, json.dump(2) + "\n", error);
}

bool ReadDistillState(const std::string& path, DistillState* state,
                      std::string* error) {
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  const Json json = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded() || !json.is_object()) {
    *error = path + ": not a JSON object";
    return false;
  }
  std::string field;
  try {
    *state = DistillState();
    field = "fingerprint";
    state->fingerprint = json.at(field).get<std::string>();
    field = "epochs_done";
    state->epochs_done = json.at(field).get<int>();
    field = "best_epoch";
    state->best_epoch = json.at(field).get<int>();
    field = "best_score";
    state->best_score = json.at(field).get<double>();
    field = "optimizer_phase";
    state->optimizer_phase = json.at(field).get<std::string>();
    field = "history";
    for (const Json& r : json.at(field)) {
      EpochRecord record;
      record.epoch = r.at("epoch").get<int>();
      record.phase = r.at("phase").get<std::string>();
      record.train_loss = r.at("train_loss").get<double>();
      record.val_mae_label_rad = r.at("val_mae_label_rad").get<double>();
      record.val_mae_truth_rad = r.at("val_mae_truth_rad").get<double>();
      record.seconds = r.at("seconds").get<double>();
      state->history.push_back(record);
    }
  } catch (const Json::exception&) {
    *error = path + ": field '" + field + "' is missing or has the wrong type";
    return false;
  }
  if (state->epochs_done < 0 ||
      state->epochs_done != static_cast<int>(state->history.size())) {
    *error = path +
             ": field 'epochs_done' = " + std::to_string(state->epochs_done) +
             " does not match the history's length";
    return false;
  }
  return true;
}

std::string DistillHistoryCsv(const std::vector<EpochRecord>& history) {
  std::string csv =
      "epoch,phase,train_loss,val_mae_label_rad,val_mae_truth_rad,seconds\n";
  for (const EpochRecord& r : history) {
    csv += std::to_string(r.epoch) + "," + r.phase + "," +
           Number(r.train_loss) + "," + Number(r.val_mae_label_rad) + "," +
           Number(r.val_mae_truth_rad) + "," + Number(r.seconds) + "\n";
  }
  return csv;
}

bool WriteDistillHistory(const std::string& path,
                         const std::vector<EpochRecord>& history,
                         std::string* error) {
  return WriteFileAtomically(path, DistillHistoryCsv(history), error);
}

}  // namespace fls3d
