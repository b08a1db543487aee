#include "io/atomic_file.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <future>

#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class AtomicFileTest : public TempDirTest {};

TEST_F(AtomicFileTest, WritesAndReadsBinaryBytes) {
  const std::string bytes("a\0b\n\r\xff", 6);
  const std::string path = Path("data.bin");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, bytes, &error)) << error;
  std::string read;
  ASSERT_TRUE(ReadFileToString(path, &read, &error)) << error;
  EXPECT_EQ(read, bytes);
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"data.bin"});
}

TEST_F(AtomicFileTest, ReplacesExistingFileWithoutLeavingTemporaries) {
  const std::string path = WriteText("out.txt", "old contents, longer");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, "new", &error)) << error;
  EXPECT_EQ(ReadText(path), "new");
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, WritesEmptyFile) {
  const std::string path = Path("empty");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, "", &error)) << error;
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(std::filesystem::file_size(path), 0u);
}

TEST_F(AtomicFileTest, MissingFolderFailsWithPathAndLeavesNothing) {
  const std::string path = Path("no_such_folder/out.txt");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(path, "x", &error));
  EXPECT_TRUE(Contains(error, path));
  EXPECT_TRUE(IsOneLine(error));
  EXPECT_TRUE(Entries(dir_).empty());
}

// rename() cannot replace a non-empty folder, so the failure happens after
// the temporary file was written: it must be removed and the destination
// left as it was.
TEST_F(AtomicFileTest, FailedRenameRemovesTemporaryAndKeepsDestination) {
  const std::string dest = Path("dest");
  ASSERT_TRUE(std::filesystem::create_directory(dest));
  WriteText("dest/keep.txt", "keep");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(dest, "payload", &error));
  EXPECT_TRUE(Contains(error, dest));
  EXPECT_TRUE(Contains(error, "rename"));
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"dest"});
  EXPECT_TRUE(std::filesystem::is_directory(dest));
  EXPECT_EQ(ReadText(Path("dest/keep.txt")), "keep");
}

TEST_F(AtomicFileTest, UnwritableFolderKeepsExistingDestination) {
  const std::string folder = Path("ro");
  ASSERT_TRUE(std::filesystem::create_directory(folder));
  const std::string path = Path("ro/out.txt");
  WriteText("ro/out.txt", "original");
  ASSERT_EQ(::chmod(folder.c_str(), 0555), 0);
  // Root ignores folder permissions, so the write runs in a child process
  // that drops to user "nobody" (65534) when started as root.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) {
      ::_exit(3);
    }
    std::string error;
    const bool ok = WriteFileAtomically(path, "replacement", &error);
    ::_exit(ok ? 1 : (error.find(path) != std::string::npos ? 0 : 2));
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_EQ(::chmod(folder.c_str(), 0755), 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "1: the write succeeded; 2: the error does not name the path; "
         "3: could not drop privileges";
  EXPECT_EQ(ReadText(path), "original");
  EXPECT_EQ(Entries(folder), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, ReadMissingFileNamesPath) {
  const std::string path = Path("missing.txt");
  std::string bytes = "unchanged", error;
  EXPECT_FALSE(ReadFileToString(path, &bytes, &error));
  EXPECT_TRUE(Contains(error, path));
  EXPECT_TRUE(Contains(error, "cannot open"));
  EXPECT_EQ(bytes, "unchanged");
}

TEST_F(AtomicFileTest, ReadFolderIsAnError) {
  std::string bytes, error;
  EXPECT_FALSE(ReadFileToString(dir_, &bytes, &error));
  EXPECT_TRUE(Contains(error, dir_));
  EXPECT_TRUE(Contains(error, "not a regular file"));
}

TEST_F(AtomicFileTest, MakeDirectoriesCreatesParentsAndAcceptsExisting) {
  const std::string path = Path("a/b/c");
  std::string error;
  ASSERT_TRUE(MakeDirectories(path, &error)) << error;
  EXPECT_TRUE(std::filesystem::is_directory(path));
  EXPECT_TRUE(MakeDirectories(path, &error)) << error;
}

TEST_F(AtomicFileTest, MakeDirectoriesOverFileFails) {
  const std::string path = WriteText("file", "x");
  std::string error;
  EXPECT_FALSE(MakeDirectories(path, &error));
  EXPECT_TRUE(Contains(error, path));
}

TEST(JoinPathTest, JoinsWithOneSeparator) {
  EXPECT_EQ(JoinPath("a", "b"), "a/b");
  EXPECT_EQ(JoinPath("a/", "b"), "a/b");
  EXPECT_EQ(JoinPath("a", "/b"), "a/b");
  EXPECT_EQ(JoinPath("a/", "/b"), "a/b");
  EXPECT_EQ(JoinPath("", "b"), "b");
  EXPECT_EQ(JoinPath("a", ""), "a");
}

// Issue 21, case 4: the files of one group appear together or not at all.
TEST_F(AtomicFileTest, AGroupRenamesOnlyOnCommit) {
  const std::string a = WriteText("a", "old a");
  std::string error;
  {
    AtomicFileGroup group;
    ASSERT_TRUE(WriteFileAtomically(a, "new a", &error)) << error;
    ASSERT_TRUE(WriteFileAtomically(Path("b"), "new b", &error)) << error;
    EXPECT_EQ(ReadText(a), "old a");  // staged, not yet in place
    EXPECT_FALSE(std::filesystem::exists(Path("b")));
    {
      AtomicFileGroup inner;  // adds to the outer group
      ASSERT_TRUE(WriteFileAtomically(Path("c"), "new c", &error));
      ASSERT_TRUE(inner.Commit(&error));
      EXPECT_FALSE(std::filesystem::exists(Path("c")));
    }
    ASSERT_TRUE(group.Commit(&error)) << error;
  }
  EXPECT_EQ(ReadText(a), "new a");
  EXPECT_EQ(ReadText(Path("b")), "new b");
  EXPECT_EQ(ReadText(Path("c")), "new c");
  EXPECT_EQ(Entries(dir_).size(), 3u);
}

TEST_F(AtomicFileTest, AGroupThatFailsOnAFullDiskChangesNothing) {
  const std::string a = WriteText("a", "old a");
  std::string error;
  {
    FileSizeLimit full(100);
    AtomicFileGroup group;
    ASSERT_TRUE(WriteFileAtomically(a, "new a", &error)) << error;
    EXPECT_FALSE(
        WriteFileAtomically(Path("b"), std::string(1000, 'b'), &error));
    EXPECT_TRUE(Contains(error, "write failed")) << error;
  }  // no Commit: a's temporary goes too
  EXPECT_EQ(ReadText(a), "old a");
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"a"});
}

// Issue 21, case 8: a FIFO in place of frames.csv, sonar.json or an image
// hung every command in open(). Now it is refused at once.
TEST_F(AtomicFileTest, ReadingAFifoIsAnErrorNotAHang) {
  const std::string path = Path("frames.csv");
  ASSERT_EQ(::mkfifo(path.c_str(), 0644), 0);
  std::string bytes, error;
  auto read = std::async(std::launch::async, [&]() {
    return ReadFileToString(path, &bytes, &error);
  });
  if (read.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    // Unblock the reader so that the test ends, then fail.
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
    read.wait();
    FAIL() << "ReadFileToString blocked on a FIFO";
  }
  EXPECT_FALSE(read.get());
  EXPECT_TRUE(Contains(error, "frames.csv: not a regular file")) << error;
}

}  // namespace
}  // namespace fls3d
