// An X display for VTK's offscreen rendering. Debian's VTK 9.1 renders
// through GLX even offscreen, so it needs an X server: when DISPLAY does not
// name a reachable server, OffscreenDisplay starts its own Xvfb, which picks
// a free display number and reports it once it accepts connections
// (-displayfd: no polling), sets DISPLAY and stops the server (and restores
// DISPLAY) when it goes out of scope.
#pragma once

#include <string>

#include <sys/types.h>

#include "robocal/status.h"

namespace robocal::report {

class OffscreenDisplay {
 public:
  OffscreenDisplay() = default;
  ~OffscreenDisplay();
  OffscreenDisplay(const OffscreenDisplay&) = delete;
  OffscreenDisplay& operator=(const OffscreenDisplay&) = delete;

  // Uses DISPLAY when its server answers, else starts Xvfb. The error says
  // why no display could be had (e.g. Xvfb not installed).
  Status Acquire();

  const std::string& display() const { return display_; }
  bool started_xvfb() const { return xvfb_pid_ > 0; }

 private:
  void Stop();

  std::string display_;
  std::string previous_display_;
  bool had_previous_display_ = false;
  pid_t xvfb_pid_ = -1;
};

}  // namespace robocal::report
