#include "staged_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include "cli_common.h"

namespace robocal::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStagingPrefix = ".robocal-staging-";

// The output as an absolute, normalised path without a trailing separator.
fs::path NormalisedOutput(const std::string& output) {
  std::error_code ec;
  fs::path path = fs::absolute(output, ec);
  if (ec) path = output;
  path = path.lexically_normal();
  if (path.filename().empty() && path.has_parent_path() && path != path.root_path()) {
    path = path.parent_path();
  }
  return path;
}

// The nearest existing folder at or above `path`'s parent.
fs::path ExistingAncestor(const fs::path& path) {
  std::error_code ec;
  fs::path folder = path.parent_path();
  while (!folder.empty() && !fs::is_directory(folder, ec)) {
    if (folder == folder.root_path()) break;
    folder = folder.parent_path();
  }
  return folder.empty() ? fs::current_path(ec) : folder;
}

// Removes the staging folders of `name` in `folder` whose process is gone
// (a run killed before it could clean up).
void RemoveStaleStaging(const fs::path& folder, const std::string& name) {
  const std::string prefix = kStagingPrefix + name + "-";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (entry.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = entry.substr(prefix.size());
    const size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos ||
        rest.find_first_not_of("0123456789") != dash) {
      continue;
    }
    const long pid = std::stol(rest.substr(0, dash));
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
      stale.push_back(it->path());
    }
  }
  for (const fs::path& path : stale) fs::remove_all(path, ec);
}

// Moves one staged file onto `destination`: rename(2), or, across file
// systems, a copy next to it renamed into place.
Status MoveFile(const fs::path& from, const fs::path& destination) {
  if (::rename(from.c_str(), destination.c_str()) == 0) return Status::Ok();
  if (errno != EXDEV) {
    return Status::Error(destination.string() + ": cannot write the output (" +
                         std::strerror(errno) + ")");
  }
  const fs::path temporary = destination.parent_path() /
                             ("." + destination.filename().string() + ".robocal-" +
                              std::to_string(::getpid()));
  std::error_code ec;
  fs::copy_file(from, temporary, fs::copy_options::overwrite_existing, ec);
  if (ec || ::rename(temporary.c_str(), destination.c_str()) != 0) {
    fs::remove(temporary, ec);
    return Status::Error(destination.string() + ": cannot write the output (" +
                         (ec ? ec.message() : std::string(std::strerror(errno))) + ")");
  }
  return Status::Ok();
}

// Holds an exclusive flock(2) on a folder while it lives.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& folder)
      : fd_(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) return;
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      ::close(fd_);
      fd_ = -1;
      break;
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  bool locked() const { return fd_ >= 0; }

 private:
  int fd_;
};

}  // namespace

StagedFolder::StagedFolder(const std::string& output) : output_(output) {
  static std::atomic<int> counter{0};
  const fs::path target = NormalisedOutput(output);
  const std::string name = target.filename().string();
  const std::string leaf = kStagingPrefix + name + "-" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter++);
  std::error_code ec;
  fs::path folder = ExistingAncestor(target);
  RemoveStaleStaging(folder, name);
  fs::path staging = folder / leaf;
  if (!fs::create_directory(staging, ec) || ec) {
    // An existing output in a folder this user may not write: stage inside it.
    std::error_code inside_ec;
    if (!fs::is_directory(target, inside_ec)) {
      throw CommandError(kExitFailure, output + ": cannot create the staging folder " +
                                           staging.string() + " (" + ec.message() + ")");
    }
    staging = target / leaf;
    if (!fs::create_directory(staging, ec) || ec) {
      throw CommandError(kExitFailure, output + ": cannot create the staging folder " +
                                           staging.string() + " (" + ec.message() + ")");
    }
  }
  staging_ = staging.string();
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string StagedFolder::Published(const std::string& file) const {
  if (file == staging_) return output_;
  if (file.compare(0, staging_.size() + 1, staging_ + "/") != 0) return file;
  return (fs::path(output_) / file.substr(staging_.size() + 1)).string();
}

Status StagedFolder::Commit() {
  committed_ = true;
  const fs::path staging = staging_;
  const fs::path target = NormalisedOutput(output_);
  const auto finish = [&](Status status) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    return status;
  };
  std::error_code ec;
  fs::create_directories(target, ec);
  if (ec || !fs::is_directory(target, ec)) {
    return finish(Status::Error(output_ + ": cannot create the output folder (" +
                                (ec ? ec.message() : std::string("not a folder")) + ")"));
  }
  // Listed before anything moves (the tree changes while the files move).
  std::vector<fs::path> entries;
  for (fs::recursive_directory_iterator it(staging, ec), end; !ec && it != end; it.increment(ec)) {
    entries.push_back(it->path());
  }
  if (ec) return finish(Status::Error(staging_ + ": cannot list the staged output (" + ec.message() + ")"));
  const FolderLock lock(target);
  if (!lock.locked()) {
    return finish(Status::Error(output_ + ": cannot lock the output folder (" +
                                std::strerror(errno) + ")"));
  }
  for (const fs::path& entry : entries) {
    const fs::path destination = target / entry.lexically_relative(staging);
    if (fs::is_directory(fs::symlink_status(entry, ec))) {
      fs::create_directories(destination, ec);
      if (ec || !fs::is_directory(destination, ec)) {
        return finish(Status::Error(destination.string() + ": cannot create the output folder (" +
                                    (ec ? ec.message() : std::string("a file is in the way")) + ")"));
      }
      continue;
    }
    const Status moved = MoveFile(entry, destination);
    if (!moved.ok()) return finish(moved);
  }
  return finish(Status::Ok());
}

Status WriteStagedFiles(const StagedFolder& staged, const std::vector<KindOutputFile>& files) {
  for (const KindOutputFile& file : files) {
    ROBOCAL_RETURN_IF_ERROR(WriteFileAtomically(staged.path() + "/" + file.name, file.text));
  }
  return Status::Ok();
}

}  // namespace robocal::cli
