#include "scene_primitives.h"

#include <algorithm>

#include <vtkBillboardTextActor3D.h>
#include <vtkCellData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>

namespace robocal::report {

Rgb StationColour(int station) {
  static constexpr Rgb kColours[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},
                                     {214, 39, 40},  {148, 103, 189}, {140, 86, 75}};
  return kColours[static_cast<size_t>(std::max(station, 0)) % 6];
}

Lines::Lines() { colours_->SetNumberOfComponents(3); }

void Lines::Add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Rgb& rgb) {
  const vtkIdType ids[2] = {points_->InsertNextPoint(a.data()), points_->InsertNextPoint(b.data())};
  cells_->InsertNextCell(2, ids);
  colours_->InsertNextTypedTuple(rgb.data());
}

vtkSmartPointer<vtkActor> Lines::MakeActor(double width) {
  vtkNew<vtkPolyData> data;
  data->SetPoints(points_);
  data->SetLines(cells_);
  data->GetCellData()->SetScalars(colours_);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetLineWidth(static_cast<float>(width));
  actor->GetProperty()->LightingOff();  // the exact colours, whatever the view
  return actor;
}

vtkSmartPointer<vtkActor> Lines::MakeTubeActor(double radius, int sides) {
  vtkNew<vtkPolyData> data;
  data->SetPoints(points_);
  data->SetLines(cells_);
  data->GetCellData()->SetScalars(colours_);
  vtkNew<vtkTubeFilter> tubes;
  tubes->SetInputData(data);
  tubes->SetRadius(radius);
  tubes->SetNumberOfSides(sides);
  tubes->CappingOn();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(tubes->GetOutputPort());
  mapper->SetScalarModeToUseCellData();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetAmbient(0.45);
  actor->GetProperty()->SetDiffuse(0.6);
  return actor;
}

Polygons::Polygons() { colours_->SetNumberOfComponents(3); }

void Polygons::Add(const std::vector<Eigen::Vector3d>& corners, const Rgb& rgb) {
  std::vector<vtkIdType> ids;
  for (const Eigen::Vector3d& corner : corners) ids.push_back(points_->InsertNextPoint(corner.data()));
  cells_->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  colours_->InsertNextTypedTuple(rgb.data());
}

vtkSmartPointer<vtkActor> Polygons::MakeActor(bool lit) {
  vtkNew<vtkPolyData> data;
  data->SetPoints(points_);
  data->SetPolys(cells_);
  data->GetCellData()->SetScalars(colours_);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  if (lit) {
    actor->GetProperty()->SetAmbient(0.5);
    actor->GetProperty()->SetDiffuse(0.5);
  } else {
    actor->GetProperty()->LightingOff();
  }
  return actor;
}

PointSet::PointSet() { colours_->SetNumberOfComponents(3); }

void PointSet::Add(const Eigen::Vector3d& p, const Rgb& rgb) {
  const vtkIdType id = points_->InsertNextPoint(p.data());
  cells_->InsertNextCell(1, &id);
  colours_->InsertNextTypedTuple(rgb.data());
}

vtkSmartPointer<vtkActor> PointSet::MakeActor(double size) {
  vtkNew<vtkPolyData> data;
  data->SetPoints(points_);
  data->SetVerts(cells_);
  data->GetCellData()->SetScalars(colours_);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetPointSize(static_cast<float>(size));
  actor->GetProperty()->LightingOff();
  return actor;
}

void AddFrame(const Rigid3d& T_b_f, double length, Lines* lines) {
  const Eigen::Vector3d origin = T_b_f.translation;
  lines->Add(origin, T_b_f * Eigen::Vector3d(length, 0, 0), kAxisRed);
  lines->Add(origin, T_b_f * Eigen::Vector3d(0, length, 0), kAxisGreen);
  lines->Add(origin, T_b_f * Eigen::Vector3d(0, 0, length), kAxisBlue);
}

void AddLabel(vtkRenderer* renderer, const Eigen::Vector3d& p_b, const std::string& text,
              int font_size) {
  vtkNew<vtkBillboardTextActor3D> label;
  label->SetInput(text.c_str());
  label->SetPosition(p_b.x(), p_b.y(), p_b.z());
  label->GetTextProperty()->SetFontSize(font_size);
  label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  renderer->AddActor(label);
}

void AddScreenText(vtkRenderer* renderer, int x, int y, const std::string& text, const Rgb& rgb,
                   int font_size) {
  vtkNew<vtkTextActor> actor;
  actor->SetInput(text.c_str());
  actor->SetDisplayPosition(x, y);
  actor->GetTextProperty()->SetFontSize(font_size);
  actor->GetTextProperty()->SetColor(rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
  renderer->AddActor2D(actor);
}

}  // namespace robocal::report
