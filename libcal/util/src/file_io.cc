#include "robocal/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace robocal {
namespace {

std::string ErrnoText(int error_number) { return std::strerror(error_number); }

// Writes all bytes to `fd`, retrying on short writes and EINTR.
bool WriteAll(int fd, const std::string& text) {
  const char* data = text.data();
  size_t remaining = text.size();
  while (remaining > 0) {
    const ssize_t written = ::write(fd, data, remaining);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    remaining -= static_cast<size_t>(written);
  }
  return true;
}

// What an existing file is, for "refusing to write: it is <kind>".
std::string FileTypeText(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISLNK(mode)) return "a symlink";
  return "not a regular file";
}

// Checks the type of an existing output; `exists` is false when lstat fails.
Status CheckOutputType(const std::string& output, OutputKind kind, struct stat* info,
                       bool* exists) {
  *exists = false;
  if (::lstat(output.c_str(), info) != 0) return Status::Ok();
  *exists = true;
  const std::string refuse = output + ": refusing to write: ";
  if (S_ISLNK(info->st_mode)) {
    return Status::Error(refuse + "it is a symlink (name the file it points to, or remove the link)");
  }
  if (kind == OutputKind::kFile && !S_ISREG(info->st_mode)) {
    return Status::Error(refuse + "it is " + FileTypeText(info->st_mode) +
                         ", expected a regular file or a new name");
  }
  if (kind == OutputKind::kFolder && !S_ISDIR(info->st_mode)) {
    return Status::Error(refuse + "it is " +
                         (S_ISREG(info->st_mode) ? std::string("a regular file")
                                                 : FileTypeText(info->st_mode)) +
                         ", expected a folder or a new name");
  }
  return Status::Ok();
}

// The registry of live temporaries for the signal handler: fixed slots of
// fixed size, so that the handler touches no allocator (async-signal-safe).
constexpr int kMaxTemporaries = 64;
constexpr size_t kMaxTemporaryPath = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };
std::atomic<int> g_slot_state[kMaxTemporaries];
char g_slot_path[kMaxTemporaries][kMaxTemporaryPath];
std::atomic<bool> g_handlers_installed{false};

extern "C" void RemoveTemporariesAndReraise(int signal_number) {
  for (int i = 0; i < kMaxTemporaries; ++i) {
    if (g_slot_state[i].load() == kLive) ::unlink(g_slot_path[i]);
  }
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(signal_number, &default_action, nullptr);
  ::raise(signal_number);
}

void InstallHandlersOnce() {
  bool expected = false;
  if (!g_handlers_installed.compare_exchange_strong(expected, true)) return;
  for (const int signal_number : {SIGINT, SIGTERM}) {
    struct sigaction previous {};
    ::sigaction(signal_number, nullptr, &previous);
    // A signal the process ignores (nohup, a parent's SIG_IGN) stays ignored;
    // a handler of the application's own is left alone.
    if (previous.sa_handler != SIG_DFL) continue;
    struct sigaction action {};
    action.sa_handler = RemoveTemporariesAndReraise;
    sigemptyset(&action.sa_mask);
    ::sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace

TemporaryFileGuard::TemporaryFileGuard(const std::string& path) {
  if (path.size() >= kMaxTemporaryPath) return;
  InstallHandlersOnce();
  for (int i = 0; i < kMaxTemporaries; ++i) {
    int expected = kFree;
    if (g_slot_state[i].compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slot_path[i], path.c_str(), path.size() + 1);
      g_slot_state[i].store(kLive);
      slot_ = i;
      return;
    }
  }
}

TemporaryFileGuard::~TemporaryFileGuard() {
  if (slot_ >= 0) g_slot_state[slot_].store(kFree);
}

namespace {

// An output that does not exist yet can be written when its nearest existing
// ancestor folder is a folder we may write in (the writers create the rest).
Status CheckOutputCanBeCreated(const std::string& output) {
  std::filesystem::path ancestor = std::filesystem::path(output).parent_path();
  std::error_code ec;
  while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec)) ancestor = ancestor.parent_path();
  if (ancestor.empty()) ancestor = ".";
  if (!std::filesystem::is_directory(ancestor, ec)) {
    return Status::Error(output + ": cannot be created: " + ancestor.string() +
                         " is not a folder");
  }
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    return Status::Error(output + ": cannot be created: no permission to write in " +
                         ancestor.string());
  }
  return Status::Ok();
}

}  // namespace

Status CheckOutputPath(const std::string& output, const std::vector<std::string>& inputs,
                       OutputKind kind) {
  struct stat info {};
  bool exists = false;
  const Status type = CheckOutputType(output, kind, &info, &exists);
  if (!type.ok()) return type;
  if (!exists) return CheckOutputCanBeCreated(output);
  for (const std::string& input : inputs) {
    struct stat input_info {};
    if (input.empty() || ::stat(input.c_str(), &input_info) != 0) continue;
    if (input_info.st_dev == info.st_dev && input_info.st_ino == info.st_ino) {
      return Status::Error(output + ": refusing to write: it is the input file " + input +
                           " (choose another output name)");
    }
  }
  return Status::Ok();
}

StatusOr<std::string> ReadTextFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Status::Error(path + ": cannot open: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open: " + ErrnoText(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read failed");
  return text.str();
}

Status WriteFileAtomically(const std::string& path, const std::string& bytes,
                           MissingFolder missing_folder) {
  struct stat existing {};
  bool exists = false;
  ROBOCAL_RETURN_IF_ERROR(CheckOutputType(path, OutputKind::kFile, &existing, &exists));
  const std::filesystem::path target(path);
  if (missing_folder == MissingFolder::kCreate && target.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) {
      return Status::Error(target.parent_path().string() + ": cannot create directory: " +
                           ec.message());
    }
  }
  const std::filesystem::path folder =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string temporary = (folder / ("." + target.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0) return Status::Error(path + ": cannot open for writing: " + ErrnoText(errno));
  const TemporaryFileGuard guard(temporary);
  // mkstemp creates 0600; give the file the usual permissions (0666 & ~umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  const bool written = WriteAll(fd, bytes) && ::fsync(fd) == 0;
  const int write_errno = errno;
  if (::close(fd) != 0 || !written) {
    std::remove(temporary.c_str());
    return Status::Error(path + ": write failed: " + ErrnoText(written ? errno : write_errno));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int rename_errno = errno;
    std::remove(temporary.c_str());
    return Status::Error(path + ": cannot write: " + ErrnoText(rename_errno));
  }
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path,
                           const std::function<Status(std::string* bytes)>& encode,
                           MissingFolder missing_folder) {
  std::string bytes;
  const Status encoded = encode(&bytes);
  if (!encoded.ok()) return Status::Error(path + ": " + encoded.message());
  return WriteFileAtomically(path, bytes, missing_folder);
}

}  // namespace robocal
