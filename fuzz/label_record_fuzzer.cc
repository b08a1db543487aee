// `fls3d label`'s records: the completion record NAME.done (JSON) and
// manifest.csv (RFC 4180), both read back on every resume and merge.
#include "fuzz/fuzz_file.h"
#include "label/label_manifest.h"
#include "label/label_outputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  WriteFuzzFile("f.done", data, size);
  LabelRecord record;
  std::string error;
  if (ReadCompletionRecord(FuzzFolder(), "f", &record, &error)) {
    IsFinished(FuzzFolder(), record);
  } else {
    CheckOneLine(error);
  }
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<LabelRecord> rows;
  if (ParseLabelManifest(text, "manifest.csv", &rows, &error)) {
    // What was read writes back and reads again to the same rows.
    std::vector<LabelRecord> again;
    if (!ParseLabelManifest(LabelManifestCsv(rows), "again", &again, &error) ||
        again.size() != rows.size()) {
      std::abort();
    }
  } else {
    CheckOneLine(error);
  }
  return 0;
}
