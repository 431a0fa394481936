// Writing a VTK render window to a PNG file: encoded in memory, then written
// with robocal::WriteFileAtomically, so a failed report leaves no half-written
// image. The window is rendered without multisampling (vtk_output.cc).
#pragma once

#include <string>

#include "robocal/status.h"

class vtkRenderWindow;

namespace robocal::report {

Status WriteWindowPng(vtkRenderWindow* window, const std::string& path);

}  // namespace robocal::report
