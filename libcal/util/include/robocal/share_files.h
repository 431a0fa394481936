// Where robocal finds its own files at run time: the folder of the running
// executable and the share/ folder (robots/, targets/, scenarios/). Used by
// the robot loader, the scenario loader and the plugin search path, so it
// lives at the bottom of the module stack (docs/architecture.md).
#pragma once

#include <string>

#include "robocal/status.h"

namespace robocal {

// The folder of the running executable (from /proc/self/exe), or "".
std::string ExecutableDirectory();

// Finds a file under share/ (robots/, targets/, scenarios/): ROBOCAL_SHARE_DIR,
// then <exe>/../share/robocal (an installed copy, wherever it was installed
// or unpacked), then the source tree's share/, then the configured install
// prefix's share/robocal. The error lists the folders searched.
StatusOr<std::string> FindShareFile(const std::string& relative_path);

}  // namespace robocal
