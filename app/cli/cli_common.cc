#include "cli_common.h"

#include <filesystem>
#include <system_error>

namespace robocal::cli {

void ThrowIfError(const Status& status, int exit_code) {
  if (!status.ok()) throw CommandError(exit_code, status.message());
}

Status EnsureDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) return Status::Error(path + ": cannot create directory: " + ec.message());
  return Status::Ok();
}

}  // namespace robocal::cli
