// The output rule (docs/cli.md "Output files", issue 11 item 4): an output
// is refused when it is an input (same inode), a symlink, or an existing
// non-regular file; WriteFileAtomically refuses the same and its temporary
// is removed on SIGTERM / SIGINT (TemporaryFileGuard).
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dataset_test_util.h"
#include "robocal/file_io.h"

namespace robocal {
namespace {

namespace fs = std::filesystem;
using dataset_test::ScratchFolder;
using dataset_test::WriteText;

std::string ReadBack(const std::string& path) {
  const StatusOr<std::string> text = ReadTextFile(path);
  return text.ok() ? *text : "<" + text.message() + ">";
}

void ExpectRefused(const Status& status, const std::string& path, const std::string& why) {
  ASSERT_FALSE(status.ok()) << path << " was accepted";
  EXPECT_EQ(status.message().rfind(path + ": refusing to write: ", 0), 0u) << status.message();
  EXPECT_NE(status.message().find(why), std::string::npos) << status.message();
}

TEST(CheckOutputPath, NewFileAndOtherRegularFileAreFine) {
  const fs::path folder = ScratchFolder();
  const std::string input = WriteText(folder / "dataset.json", "{}");
  EXPECT_TRUE(CheckOutputPath((folder / "result.json").string(), {input}).ok());
  const std::string old_result = WriteText(folder / "old.json", "{}");
  EXPECT_TRUE(CheckOutputPath(old_result, {input}).ok());
  EXPECT_TRUE(CheckOutputPath((folder / "new_folder").string(), {input}, OutputKind::kFolder).ok());
  EXPECT_TRUE(CheckOutputPath(folder.string(), {input}, OutputKind::kFolder).ok());
}

TEST(CheckOutputPath, TheInputItselfIsRefused) {
  const fs::path folder = ScratchFolder();
  const std::string input = WriteText(folder / "dataset.json", "{}");
  ExpectRefused(CheckOutputPath(input, {"missing.json", input}), input, "it is the input file");
  // Another name of the same inode: a hard link, and a path through "./".
  fs::create_hard_link(input, folder / "hard_link.json");
  ExpectRefused(CheckOutputPath((folder / "hard_link.json").string(), {input}),
                (folder / "hard_link.json").string(), "it is the input file " + input);
  const std::string dotted = (folder / "." / "dataset.json").string();
  ExpectRefused(CheckOutputPath(dotted, {input}), dotted, "it is the input file");
}

TEST(CheckOutputPath, SymlinkFifoDeviceAndFolderAreRefused) {
  const fs::path folder = ScratchFolder();
  const std::string target = WriteText(folder / "target.json", "keep");
  fs::create_symlink(target, folder / "link.json");
  ExpectRefused(CheckOutputPath((folder / "link.json").string(), {}),
                (folder / "link.json").string(), "it is a symlink");
  const std::string fifo = (folder / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectRefused(CheckOutputPath(fifo, {}), fifo, "it is a FIFO");
  ExpectRefused(CheckOutputPath("/dev/null", {}), "/dev/null", "it is a character device");
  ExpectRefused(CheckOutputPath(folder.string(), {}), folder.string(), "it is a directory");
  ExpectRefused(CheckOutputPath(target, {}, OutputKind::kFolder), target,
                "it is a regular file, expected a folder");
}

TEST(WriteFileAtomically, RefusesSymlinksAndNonRegularFiles) {
  const fs::path folder = ScratchFolder();
  const std::string target = WriteText(folder / "target.json", "keep");
  const std::string link = (folder / "link.json").string();
  fs::create_symlink(target, link);
  ExpectRefused(WriteFileAtomically(link, std::string("new")), link, "it is a symlink");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(ReadBack(target), "keep");
  const std::string fifo = (folder / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectRefused(WriteFileAtomically(fifo, std::string("new")), fifo, "it is a FIFO");
  struct stat info {};
  ASSERT_EQ(::lstat(fifo.c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode));
  // Nothing else was left in the folder (no temporary).
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) files += entry.path().empty() ? 0 : 1;
  EXPECT_EQ(files, 3);
}

// In a child process: guard a file, then SIGTERM (SIGINT) itself. The child
// must die of the signal (re-raised) and the file must be gone.
void ExpectRemovedOnSignal(int signal_number) {
  const fs::path folder = ScratchFolder();
  const std::string temporary = WriteText(folder / (".result.json." + std::to_string(signal_number)), "x");
  const std::string kept = WriteText(folder / "kept.json", "x");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    {
      const TemporaryFileGuard released(kept);  // unregistered before the signal
    }
    const TemporaryFileGuard guard(temporary);
    ::raise(signal_number);
    ::_exit(0);  // not reached: the handler re-raises with the default action
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << "status " << status;
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_TRUE(fs::exists(kept));
}

TEST(TemporaryFileGuard, RemovesTheFileOnSigterm) { ExpectRemovedOnSignal(SIGTERM); }

TEST(TemporaryFileGuard, RemovesTheFileOnSigint) { ExpectRemovedOnSignal(SIGINT); }

}  // namespace
}  // namespace robocal
