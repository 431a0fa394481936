// Small VTK building blocks of the 3D cell figure (scene_view.cc): coloured
// line segments, tubes, filled polygons, frame axes and labels, all in the
// base frame b (p_b = T_b_f * p_f).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include "colours.h"
#include "robocal/rigid3.h"

class vtkRenderer;

namespace robocal::report {

constexpr Rgb kAxisRed = {220, 30, 30};
constexpr Rgb kAxisGreen = {30, 170, 30};
constexpr Rgb kAxisBlue = {30, 30, 220};
constexpr Rgb kTickGrey = {90, 90, 90};

// Line segments with one colour per segment; MakeActor draws them as lines
// of `width` px, MakeTubeActor as tubes of `radius` m (lit, so 3D).
class Lines {
 public:
  Lines();
  void Add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Rgb& rgb);
  vtkSmartPointer<vtkActor> MakeActor(double width);
  vtkSmartPointer<vtkActor> MakeTubeActor(double radius, int sides);
  int size() const { return static_cast<int>(cells_->GetNumberOfCells()); }

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> cells_;
  vtkNew<vtkUnsignedCharArray> colours_;
};

// Filled planar polygons, one colour each.
class Polygons {
 public:
  Polygons();
  void Add(const std::vector<Eigen::Vector3d>& corners, const Rgb& rgb);
  // `lit`: shaded by the view's light (a solid such as a CAD mesh), else the
  // exact colours (plates).
  vtkSmartPointer<vtkActor> MakeActor(bool lit = false);

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> cells_;
  vtkNew<vtkUnsignedCharArray> colours_;
};

// Points drawn as squares of `size` px, one colour each (a scan).
class PointSet {
 public:
  PointSet();
  void Add(const Eigen::Vector3d& p, const Rgb& rgb);
  vtkSmartPointer<vtkActor> MakeActor(double size);
  int size() const { return static_cast<int>(points_->GetNumberOfPoints()); }

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> cells_;
  vtkNew<vtkUnsignedCharArray> colours_;
};

// The axes of frame f drawn in b: origin T_b_f * 0, x red, y green, z blue.
void AddFrame(const Rigid3d& T_b_f, double length, Lines* lines);

// A text label anchored at p_b, always facing the viewer.
void AddLabel(vtkRenderer* renderer, const Eigen::Vector3d& p_b, const std::string& text,
              int font_size = 18);

// A line of 2D text at display position (x, y) px from the bottom left.
void AddScreenText(vtkRenderer* renderer, int x, int y, const std::string& text, const Rgb& rgb,
                   int font_size);

}  // namespace robocal::report
