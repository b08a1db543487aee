// Atomic file output: every file fls3d writes goes through here, so that an
// interrupted run never leaves a truncated file that looks complete
// (FORMAT.md). Data is written to a temporary file in the destination folder,
// flushed, then renamed over the destination.
#ifndef FLS3D_IO_ATOMIC_FILE_H_
#define FLS3D_IO_ATOMIC_FILE_H_

#include <string>

namespace fls3d {

// Writes `bytes` to `path` atomically. False, with "path: reason", on failure;
// `path` is then untouched and no temporary file is left behind.
bool WriteFileAtomically(const std::string& path, const std::string& bytes,
                         std::string* error);

// Reads a whole file. False, with "path: reason", when it cannot be read.
bool ReadFileToString(const std::string& path, std::string* bytes,
                      std::string* error);

// Creates a folder and its parents if missing. False with a message on error.
bool MakeDirectories(const std::string& path, std::string* error);

// `folder/name`, without doubling the separator.
std::string JoinPath(const std::string& folder, const std::string& name);

}  // namespace fls3d

#endif  // FLS3D_IO_ATOMIC_FILE_H_
