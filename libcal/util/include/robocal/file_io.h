// Whole-file text I/O with the project's error convention (docs/conventions.md
// "Errors"): every failure names the file and the reason, in one line.
#pragma once

#include <string>

#include "robocal/status.h"

namespace robocal {

// Reads a whole file. Errors: "<path>: cannot open: No such file or directory",
// "<path>: cannot open: is a directory", "<path>: read failed".
StatusOr<std::string> ReadTextFile(const std::string& path);

// Writes `text` to `path` atomically: a temporary file in the same folder is
// written, flushed to disk and renamed over `path`. A failure leaves `path`
// untouched (old content or absent) and removes the temporary file.
Status WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace robocal
