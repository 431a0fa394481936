#include "robocal/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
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

}  // namespace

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
