// Atomic file output: every file fls3d writes goes through here, so that an
// interrupted run never leaves a truncated file that looks complete
// (FORMAT.md). Data is written to a temporary file in the destination folder,
// flushed, then renamed over the destination.
#ifndef FLS3D_IO_ATOMIC_FILE_H_
#define FLS3D_IO_ATOMIC_FILE_H_

#include <string>
#include <utility>
#include <vector>

namespace fls3d {

// Writes `bytes` to `path` atomically. False, with "path: reason", on failure;
// `path` is then untouched and no temporary file is left behind. Inside an
// AtomicFileGroup (on the same thread) the rename waits for the group.
bool WriteFileAtomically(const std::string& path, const std::string& bytes,
                         std::string* error);

// The outputs of one command for one frame (or one run) appear together or
// not at all (issue 21, case 4: a full disk left an .elevation.npy without
// its report). While a group lives, every WriteFileAtomically on this thread
// (also through WriteNpyFloat32, WritePngImage, WritePicture, ...) writes
// and fsyncs its temporary file only; Commit() then renames them all, in the
// order written. A group destroyed without Commit() removes its temporaries,
// leaving every destination as it was. Renames do not allocate disk space,
// so a full disk fails the group before any destination changes; a process
// killed during the renames (microseconds) can still leave a part, which is
// why each command writes the file that says "complete" (a report, a
// completion record) last. A group inside another adds to the outer one.
class AtomicFileGroup {
 public:
  AtomicFileGroup();
  ~AtomicFileGroup();
  AtomicFileGroup(const AtomicFileGroup&) = delete;
  AtomicFileGroup& operator=(const AtomicFileGroup&) = delete;

  // Renames every staged file. False with "path: rename failed: reason"
  // (the files not renamed yet are removed).
  bool Commit(std::string* error);

  // Used by WriteFileAtomically: the innermost group of this thread, or null.
  static AtomicFileGroup* Active();
  void Stage(const std::string& temp_path, const std::string& path);

 private:
  AtomicFileGroup* outer_;
  std::vector<std::pair<std::string, std::string>> staged_;  // temp, final
};

// Reads a whole file. False, with "path: reason", when it cannot be read.
bool ReadFileToString(const std::string& path, std::string* bytes,
                      std::string* error);

// Creates a folder and its parents if missing. False with a message on error.
bool MakeDirectories(const std::string& path, std::string* error);

// `folder/name`, without doubling the separator.
std::string JoinPath(const std::string& folder, const std::string& name);

}  // namespace fls3d

#endif  // FLS3D_IO_ATOMIC_FILE_H_
