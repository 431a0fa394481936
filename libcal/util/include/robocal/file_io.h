// Whole-file text I/O with the project's error convention (docs/conventions.md
// "Errors"): every failure names the file and the reason, in one line.
#pragma once

#include <functional>
#include <string>

#include "robocal/status.h"

namespace robocal {

// Reads a whole file. Errors: "<path>: cannot open: No such file or directory",
// "<path>: cannot open: is a directory", "<path>: read failed".
StatusOr<std::string> ReadTextFile(const std::string& path);

// What WriteFileAtomically does when the folder of `path` does not exist.
enum class MissingFolder {
  kFail,    // error "<path>: cannot open for writing: No such file or directory"
  kCreate,  // create it (and its parents) first; error names the folder
};

// The project's one atomic file writer. Writes `bytes` (text or binary) to
// `path`: a temporary file in the same folder is written, fsync'ed, closed
// and renamed over `path`. A failure leaves `path` untouched (old content or
// absent) and removes the temporary file. Errors name the path:
// "<path>: cannot open for writing: <reason>", "<path>: write failed: <reason>",
// "<path>: cannot write: <reason>" (rename).
Status WriteFileAtomically(const std::string& path, const std::string& bytes,
                           MissingFolder missing_folder = MissingFolder::kFail);

// Variant for encoders (PNG, binary formats): `encode` fills `bytes` in
// memory (cv::imencode, vtkPNGWriter::WriteToMemory, ...); only when it
// succeeds are the bytes written with WriteFileAtomically. An encoder error
// is returned as "<path>: <encoder message>" and nothing is written.
Status WriteFileAtomically(const std::string& path,
                           const std::function<Status(std::string* bytes)>& encode,
                           MissingFolder missing_folder = MissingFolder::kFail);

}  // namespace robocal
