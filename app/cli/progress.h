// Progress of long work (detection, benches): one bar redrawn in place when
// stdout is a terminal, plain lines (at most one per 10 % and the last)
// when it is not (logs, CI), nothing when quiet. Thread-safe: workers may
// call Step() and Line() concurrently.
//
//   Progress progress("detect", images, quiet);
//   for (...) { ...; progress.Step(); }
#pragma once

#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>

namespace robocal::cli {

class Progress {
 public:
  enum class Mode { kBar, kLines, kQuiet };

  // Mode from quiet and isatty(fileno(out)).
  Progress(std::string label, int total, bool quiet, std::FILE* out = stdout);
  // For tests: a fixed mode.
  Progress(std::string label, int total, Mode mode, std::FILE* out);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // One more item done.
  void Step();
  // A message line that does not break the bar (printed even when quiet is
  // false only; quiet drops it too).
  void Line(const std::string& text);

  Mode mode() const { return mode_; }

 private:
  void Draw(int done);

  std::string label_;
  int total_;
  Mode mode_;
  std::FILE* out_;
  std::atomic<int> done_{0};
  int last_decile_ = 0;  // tenths already reported by a line
  bool bar_open_ = false;
  std::mutex mutex_;
};

}  // namespace robocal::cli
