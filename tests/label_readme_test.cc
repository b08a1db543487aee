// The README's Python snippet for reading `fls3d label` outputs, kept
// working: it is cut out of README.md, run with python3 + numpy on a
// labelled copy of the sample, and checked against manifest.csv.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "label/label_manifest.h"
#include "test_support/label_test_util.h"
#include "tests/cli_runner.h"

namespace fls3d {
namespace {

// The first ```python block after the README heading `heading`.
std::string PythonBlockAfter(const std::string& readme,
                             const std::string& heading) {
  const size_t at = readme.find(heading);
  if (at == std::string::npos) return std::string();
  const std::string fence = "```python\n";
  const size_t begin = readme.find(fence, at);
  if (begin == std::string::npos) return std::string();
  const size_t end = readme.find("\n```", begin + fence.size());
  if (end == std::string::npos) return std::string();
  return readme.substr(begin + fence.size(), end - begin - fence.size() + 1);
}

// A python3 that can import numpy (Debian's python3-numpy), or "".
std::string PythonWithNumpy() {
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    const std::string probe =
        std::string(python) + " -c 'import numpy' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return python;
  }
  return std::string();
}

TEST(LabelReadmeTest, ThePythonSnippetReadsTheManifestAndLabels) {
  const std::string snippet = PythonBlockAfter(
      ReadWholeFile(std::string(FLS3D_SOURCE_DIR) + "/README.md"),
      "### Reading the labels from Python");
  ASSERT_FALSE(snippet.empty()) << "README.md lost its label snippet";
  const std::string python = PythonWithNumpy();
  if (python.empty()) {
    GTEST_SKIP() << "no python3 with numpy (Debian: apt-get install "
                    "python3-numpy); the README snippet was not run";
  }
  const std::string dir = MakeTempDir("label_readme");
  const std::string seq = MakeSampleCopies(dir + "/seq", 1);
  const CliResult r =
      RunFls3d("label --dataset " + seq + " --output " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<LabelRecord> rows;
  std::string error;
  ASSERT_TRUE(ReadLabelManifest(dir + "/out/manifest.csv", &rows, &error));
  int trainable = 0;
  for (const LabelRecord& row : rows) trainable += row.status == kLabelOk;
  ASSERT_GT(trainable, 0);

  const std::string script = dir + "/snippet.py";
  {
    std::ofstream f(script);
    f << snippet << R"(
import sys
data = LabelDataset(sys.argv[1])
assert len(data) == int(sys.argv[2]), (len(data), sys.argv[2])
for i in range(len(data)):
    item = data[i]
    assert item["elevation"].shape == (128, 32), item["elevation"].shape
    assert item["elevation"].dtype == np.float32
    assert item["mask"].dtype == bool
    assert int(item["mask"].sum()) == int(data.rows[i]["num_training_pixels"])
    assert np.isfinite(item["elevation"][item["mask"]]).all()
    assert item["sigma"].shape == (128, 32)
    assert (item["sigma"][item["mask"]] > 0).all()
    assert np.abs(item["elevation"]).max() <= np.radians(7.0) + 1e-6
    assert os.path.isfile(item["image_path"]), item["image_path"]
print("snippet ok", len(data))
)";
  }
  // Run from another folder: the manifest's paths are relative to its own.
  const std::string command = "cd / && " + python + " " + script + " " + dir +
                              "/out " + std::to_string(trainable) + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = ::pclose(pipe);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("snippet ok " + std::to_string(trainable)),
            std::string::npos)
      << output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fls3d
