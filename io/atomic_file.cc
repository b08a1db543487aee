#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;

std::string ErrnoText(int errnum) { return std::strerror(errnum); }

// Distinguishes concurrent writers of the same destination within one
// process; the pid distinguishes processes.
std::atomic<unsigned> temp_counter{0};

// ".NAME.tmp.<pid>.<counter>" beside `path`, so that the final rename stays
// within one file system (and is therefore atomic).
std::string TempPathFor(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const std::string folder =
      slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string name =
      slash == std::string::npos ? path : path.substr(slash + 1);
  return folder + "." + name + ".tmp." + std::to_string(::getpid()) + "." +
         std::to_string(temp_counter.fetch_add(1));
}

// write() may write less than asked and may be interrupted.
bool WriteAll(int fd, const std::string& bytes, int* errnum) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      *errnum = errno;
      return false;
    }
    done += static_cast<size_t>(n);
  }
  return true;
}

thread_local AtomicFileGroup* active_group = nullptr;

}  // namespace

AtomicFileGroup::AtomicFileGroup() : outer_(active_group) {
  active_group = this;
}

AtomicFileGroup::~AtomicFileGroup() {
  for (const auto& [temp, path] : staged_) ::unlink(temp.c_str());
  active_group = outer_;
}

AtomicFileGroup* AtomicFileGroup::Active() {
  AtomicFileGroup* group = active_group;
  while (group != nullptr && group->outer_ != nullptr) group = group->outer_;
  return group;
}

void AtomicFileGroup::Stage(const std::string& temp_path,
                            const std::string& path) {
  staged_.emplace_back(temp_path, path);
}

bool AtomicFileGroup::Commit(std::string* error) {
  if (outer_ != nullptr) return true;  // the outermost group renames
  for (size_t i = 0; i < staged_.size(); ++i) {
    const auto& [temp, path] = staged_[i];
    if (::rename(temp.c_str(), path.c_str()) != 0) {
      const int errnum = errno;
      staged_.erase(staged_.begin(), staged_.begin() + i);
      return Fail(error, path + ": rename failed: " + ErrnoText(errnum));
    }
  }
  staged_.clear();
  return true;
}

bool WriteFileAtomically(const std::string& path, const std::string& bytes,
                         std::string* error) {
  if (path.empty() || path.back() == '/') {
    return Fail(error, "'" + path + "': not a file path");
  }
  const std::string temp_path = TempPathFor(path);
  const int fd =
      ::open(temp_path.c_str(),
             O_WRONLY | O_CREAT | O_EXCL | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Fail(error, path + ": cannot create temporary file " + temp_path +
                           ": " + ErrnoText(errno));
  }
  int errnum = 0;
  std::string stage;
  if (!WriteAll(fd, bytes, &errnum)) {
    stage = "write";
  } else if (::fsync(fd) != 0) {
    errnum = errno;
    stage = "fsync";
  }
  // close() can report a deferred write error (e.g. on NFS).
  if (::close(fd) != 0 && stage.empty()) {
    errnum = errno;
    stage = "close";
  }
  if (stage.empty() && AtomicFileGroup::Active() != nullptr) {
    AtomicFileGroup::Active()->Stage(temp_path, path);
    return true;
  }
  if (stage.empty() && ::rename(temp_path.c_str(), path.c_str()) != 0) {
    errnum = errno;
    stage = "rename";
  }
  if (!stage.empty()) {
    ::unlink(temp_path.c_str());
    return Fail(error, path + ": " + stage + " failed: " + ErrnoText(errnum));
  }
  return true;
}

bool ReadFileToString(const std::string& path, std::string* bytes,
                      std::string* error) {
  // A FIFO (or a device) in place of the file would block open() forever
  // (issue 21, case 8): refuse anything but a regular file before opening,
  // and open without blocking in case it was swapped in between.
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode)) {
    return Fail(error, path + ": not a regular file");
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int errnum = errno;
    return Fail(error, path + ": cannot open: " + ErrnoText(errnum));
  }
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    return Fail(error, path + ": not a regular file");
  }
  std::string data;
  data.reserve(static_cast<size_t>(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0) {
      if (errno == EINTR) continue;
      const int errnum = errno;
      ::close(fd);
      return Fail(error, path + ": read failed: " + ErrnoText(errnum));
    }
    if (n == 0) break;
    data.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  *bytes = std::move(data);
  return true;
}

bool MakeDirectories(const std::string& path, std::string* error) {
  if (path.empty()) return Fail(error, "cannot create a folder with no name");
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) {
    return Fail(error, path + ": cannot create folder: " + ec.message());
  }
  if (!std::filesystem::is_directory(path, ec)) {
    return Fail(error, path + ": exists and is not a folder");
  }
  return true;
}

std::string JoinPath(const std::string& folder, const std::string& name) {
  if (folder.empty()) return name;
  if (name.empty()) return folder;
  const bool folder_slash = folder.back() == '/';
  const bool name_slash = name.front() == '/';
  if (folder_slash && name_slash) return folder + name.substr(1);
  if (folder_slash || name_slash) return folder + name;
  return folder + "/" + name;
}

}  // namespace fls3d
