// Test-only: libFuzzer harnesses hand the parsers a real file, so that the
// path a user's input takes (ReadFileToString, the .aris stream reader) is
// the one fuzzed. One file per process, rewritten for every input.
#ifndef FLS3D_FUZZ_FUZZ_FILE_H_
#define FLS3D_FUZZ_FUZZ_FILE_H_

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fls3d {

// A folder of this process's own under the temp folder.
inline const std::string& FuzzFolder() {
  static const std::string folder = [] {
    const std::string f = std::filesystem::temp_directory_path().string() +
                          "/fls3d_fuzz_" + std::to_string(::getpid());
    std::filesystem::create_directories(f);
    return f;
  }();
  return folder;
}

// Writes the input to FuzzFolder()/name; returns the path.
inline std::string WriteFuzzFile(const std::string& name, const uint8_t* data,
                                 size_t size) {
  const std::string path = FuzzFolder() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data),
            static_cast<std::streamsize>(size));
  return path;
}

// Every error message is one line (the project's rule for bad input).
inline void CheckOneLine(const std::string& error) {
  if (error.empty() || error.find('\n') != std::string::npos) std::abort();
}

}  // namespace fls3d

#endif  // FLS3D_FUZZ_FUZZ_FILE_H_
