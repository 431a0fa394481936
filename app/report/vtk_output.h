// Writing a VTK render window to a PNG file atomically (temporary file in the
// same folder, then rename), so a failed report leaves no half-written image.
#pragma once

#include <string>

#include "robocal/status.h"

class vtkRenderWindow;

namespace robocal::report {

Status WriteWindowPng(vtkRenderWindow* window, const std::string& path);

}  // namespace robocal::report
