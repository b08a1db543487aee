// Runs the fls3d binary from end-to-end tests and captures what it printed.
#ifndef FLS3D_TESTS_CLI_RUNNER_H_
#define FLS3D_TESTS_CLI_RUNNER_H_

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace fls3d {

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty folder for one test.
inline std::string MakeTempDir(const std::string& tag) {
  std::random_device rd;
  const std::string dir = std::filesystem::temp_directory_path().string() +
                          "/fls3d_" + tag + "_" + std::to_string(rd());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string Fls3dBinary() {
  return std::string(FLS3D_BINARY_DIR) + "/apps/fls3d";
}

// Runs `fls3d <args>` (args are passed to the shell as written).
inline CliResult RunFls3d(const std::string& args) {
  const std::string dir = MakeTempDir("cli");
  const std::string out = dir + "/stdout", err = dir + "/stderr";
  const std::string command =
      Fls3dBinary() + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadWholeFile(out);
  result.err = ReadWholeFile(err);
  std::filesystem::remove_all(dir);
  return result;
}

}  // namespace fls3d

#endif  // FLS3D_TESTS_CLI_RUNNER_H_
