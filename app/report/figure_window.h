// One render window for all figures of a report (no VTK in this header, so
// that commands outside app/report can open a scope; vtk_output.h).
//
// Creating a window is the dear part of a figure with Mesa's software
// rasteriser (an X window, a GL context, every shader compiled by LLVM
// again), so while a FigureWindowScope lives every figure renders into one
// shared offscreen window: FigureWindow() (vtk_output.h) hands it out
// resized, its previous renderers removed. Outside a scope each figure gets
// a window of its own.
#pragma once

namespace robocal::report {

// Not nestable (a second scope is a programmer error: std::logic_error).
// Destroy it before the X display goes (declare it after the OffscreenDisplay).
class FigureWindowScope {
 public:
  FigureWindowScope();
  ~FigureWindowScope();
  FigureWindowScope(const FigureWindowScope&) = delete;
  FigureWindowScope& operator=(const FigureWindowScope&) = delete;
};

}  // namespace robocal::report
