// Whole-file text I/O with the project's error convention (docs/conventions.md
// "Errors"): every failure names the file and the reason, in one line.
#pragma once

#include <functional>
#include <string>
#include <vector>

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
// "<path>: cannot write: <reason>" (rename). An existing `path` that is not a
// regular file, or is a symlink, is refused ("<path>: refusing to write: ...",
// as CheckOutputPath) before anything is written. The temporary is removed
// when the process gets SIGINT or SIGTERM (TemporaryFileGuard).
Status WriteFileAtomically(const std::string& path, const std::string& bytes,
                           MissingFolder missing_folder = MissingFolder::kFail);

// Variant for encoders (PNG, binary formats): `encode` fills `bytes` in
// memory (cv::imencode, vtkPNGWriter::WriteToMemory, ...); only when it
// succeeds are the bytes written with WriteFileAtomically. An encoder error
// is returned as "<path>: <encoder message>" and nothing is written.
Status WriteFileAtomically(const std::string& path,
                           const std::function<Status(std::string* bytes)>& encode,
                           MissingFolder missing_folder = MissingFolder::kFail);

// What an output path names: one file, or a folder the command fills.
enum class OutputKind { kFile, kFolder };

// The rule of docs/cli.md "Output files": a command writes nothing that
// could destroy data. Returns an error, "<output>: refusing to write: <why>",
// when `output`
//   - is a symlink (even one to a regular file: the link would be replaced);
//   - exists and is not what `kind` expects: a FIFO, a character or block
//     device (/dev/null, /dev/full), a socket, a directory where a file is
//     expected, or a file where a folder is expected;
//   - exists and is one of `inputs` (same st_dev and st_ino; inputs that do
//     not exist are ignored).
// An output that does not exist yet is fine. Call it before any work.
Status CheckOutputPath(const std::string& output, const std::vector<std::string>& inputs,
                       OutputKind kind = OutputKind::kFile);

// Registers a temporary file for removal on SIGINT and SIGTERM while the
// guard lives (the handler unlinks every live temporary, then re-raises the
// signal with its default action). The destructor only unregisters; removing
// or renaming the file is the owner's job. WriteFileAtomically guards its
// temporary. At most 64 temporaries are guarded at a time; further ones are
// not (their removal on a signal is then not guaranteed).
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(const std::string& path);
  ~TemporaryFileGuard();
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;

 private:
  int slot_ = -1;
};

}  // namespace robocal
