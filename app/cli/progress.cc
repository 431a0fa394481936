#include "progress.h"

#include <algorithm>

#include <unistd.h>

namespace robocal::cli {
namespace {

constexpr int kBarWidth = 30;

Progress::Mode ModeFor(bool quiet, std::FILE* out) {
  if (quiet) return Progress::Mode::kQuiet;
  return isatty(fileno(out)) != 0 ? Progress::Mode::kBar : Progress::Mode::kLines;
}

}  // namespace

Progress::Progress(std::string label, int total, bool quiet, std::FILE* out)
    : Progress(std::move(label), total, ModeFor(quiet, out), out) {}

Progress::Progress(std::string label, int total, Mode mode, std::FILE* out)
    : label_(std::move(label)), total_(std::max(total, 0)), mode_(mode), out_(out) {}

Progress::~Progress() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (bar_open_) std::fputc('\n', out_);
  std::fflush(out_);
}

void Progress::Step() {
  const int done = ++done_;
  if (mode_ == Mode::kQuiet) return;
  std::lock_guard<std::mutex> lock(mutex_);
  Draw(done);
}

void Progress::Draw(int done) {
  if (mode_ == Mode::kBar) {
    const int filled = total_ > 0 ? std::min(done, total_) * kBarWidth / total_ : kBarWidth;
    std::fprintf(out_, "\r%s [%s%s] %d/%d", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(kBarWidth - filled, ' ').c_str(), done, total_);
    bar_open_ = true;
    if (done >= total_) {
      std::fputc('\n', out_);
      bar_open_ = false;
    }
  } else {
    // One line per completed tenth, and the last.
    const int decile = total_ > 0 ? std::min(done, total_) * 10 / total_ : 10;
    if (decile == last_decile_ && done < total_) return;
    last_decile_ = decile;
    std::fprintf(out_, "%s: %d/%d (%d %%)\n", label_.c_str(), done, total_,
                 total_ > 0 ? 100 * std::min(done, total_) / total_ : 100);
  }
  std::fflush(out_);
}

void Progress::Line(const std::string& text) {
  if (mode_ == Mode::kQuiet) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (bar_open_) std::fputs("\r\033[K", out_);
  std::fprintf(out_, "%s\n", text.c_str());
  if (bar_open_) Draw(done_);
  std::fflush(out_);
}

}  // namespace robocal::cli
