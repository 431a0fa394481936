// The render window of the report figures (one shared window inside a
// FigureWindowScope, figure_window.h) and writing it to a PNG file.
//
// WriteWindowPng encodes in memory, then writes with
// robocal::WriteFileAtomically, so a failed report leaves no half-written
// image. Windows render without multisampling (vtk_output.cc).
#pragma once

#include <string>

#include <vtkSmartPointer.h>

#include "figure_window.h"
#include "robocal/status.h"

class vtkContextView;
class vtkRenderWindow;

namespace robocal::report {

// An offscreen window of width x height px with no renderer in it.
vtkSmartPointer<vtkRenderWindow> FigureWindow(int width, int height);

// Makes `view` render into FigureWindow(width, height), white background.
void UseFigureWindow(vtkContextView* view, int width, int height);

Status WriteWindowPng(vtkRenderWindow* window, const std::string& path);

}  // namespace robocal::report
