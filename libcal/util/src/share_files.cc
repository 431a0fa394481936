// Executable folder and share/ lookup (robocal/share_files.h).
#include "robocal/share_files.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

namespace robocal {
namespace {

namespace fs = std::filesystem;

// Absolute, normalised form of `path` (symlinks resolved when it exists).
std::string CanonicalOrAbsolute(const std::string& path) {
  std::error_code ec;
  fs::path canonical = fs::canonical(path, ec);
  if (!ec) return canonical.string();
  return fs::absolute(path, ec).lexically_normal().string();
}

}  // namespace

std::string ExecutableDirectory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return exe.parent_path().string();
}

StatusOr<std::string> FindShareFile(const std::string& relative_path) {
  std::vector<std::string> roots;
  if (const char* env = std::getenv("ROBOCAL_SHARE_DIR"); env != nullptr && *env != '\0') {
    roots.push_back(env);
  }
  // An installed executable (bin/robocal) finds the share folder of its own
  // prefix before the source tree it was built from, so that a relocated
  // install (cmake --install --prefix, a .deb) never reads the build
  // machine's files; in the build tree that folder does not exist.
  const std::string exe_dir = ExecutableDirectory();
  if (!exe_dir.empty()) roots.push_back(exe_dir + "/../share/robocal");
  roots.push_back(ROBOCAL_SOURCE_SHARE_DIR);
  const fs::path install_share_dir = ROBOCAL_INSTALL_SHARE_DIR;
  roots.push_back(install_share_dir.is_absolute()
                      ? install_share_dir.string()
                      : std::string(ROBOCAL_INSTALL_PREFIX) + "/" + install_share_dir.string());

  std::string searched;
  for (const std::string& root : roots) {
    const fs::path candidate = fs::path(root) / relative_path;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return CanonicalOrAbsolute(candidate.string());
    searched += (searched.empty() ? "" : ", ") + fs::path(root).lexically_normal().string();
  }
  return Status::Error(relative_path + ": not found in the share folders (" + searched +
                       "; set ROBOCAL_SHARE_DIR to add one)");
}

}  // namespace robocal
