#include "cli_common.h"

#include <filesystem>
#include <system_error>

#include "robocal/file_io.h"

namespace robocal::cli {

void ThrowIfError(const Status& status, int exit_code) {
  if (!status.ok()) throw CommandError(exit_code, status.message());
}

Status WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (!folder.empty()) ROBOCAL_RETURN_IF_ERROR(EnsureDirectory(folder.string()));
  return robocal::WriteFileAtomically(path, text);
}

Status EnsureDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) return Status::Error(path + ": cannot create directory: " + ec.message());
  return Status::Ok();
}

}  // namespace robocal::cli
