#include "correlation_heatmap.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "chart_helpers.h"
#include "scene_primitives.h"
#include "vtk_output.h"

namespace robocal::report {
namespace {

constexpr int kWidth = 1280;
constexpr int kLabelSpace = 190;  // px for the parameter names left of and above the grid
constexpr Rgb kNegative = {33, 102, 172};
constexpr Rgb kPositive = {178, 24, 43};

// Screen-space quads (display coordinates, origin bottom left).
class Quads {
 public:
  Quads() { colours_->SetNumberOfComponents(3); }
  void Add(double x0, double y0, double x1, double y1, const Rgb& rgb) {
    const vtkIdType ids[4] = {points_->InsertNextPoint(x0, y0, 0), points_->InsertNextPoint(x1, y0, 0),
                              points_->InsertNextPoint(x1, y1, 0), points_->InsertNextPoint(x0, y1, 0)};
    cells_->InsertNextCell(4, ids);
    colours_->InsertNextTypedTuple(rgb.data());
  }
  void AddTo(vtkRenderer* renderer) {
    vtkNew<vtkPolyData> data;
    data->SetPoints(points_);
    data->SetPolys(cells_);
    data->GetCellData()->SetScalars(colours_);
    vtkNew<vtkCoordinate> display;
    display->SetCoordinateSystemToDisplay();
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(data);
    mapper->SetTransformCoordinate(display);
    vtkNew<vtkActor2D> actor;
    actor->SetMapper(mapper);
    renderer->AddActor2D(actor);
  }

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> cells_;
  vtkNew<vtkUnsignedCharArray> colours_;
};

void AddText(vtkRenderer* renderer, double x, double y, const std::string& text, int size,
             int justification, double orientation_deg, const Rgb& rgb = {25, 25, 25}) {
  vtkNew<vtkTextActor> actor;
  actor->SetInput(text.c_str());
  actor->SetDisplayPosition(static_cast<int>(x), static_cast<int>(y));
  vtkTextProperty* property = actor->GetTextProperty();
  property->SetFontSize(size);
  property->SetJustification(justification);
  property->SetVerticalJustificationToCentered();
  property->SetOrientation(orientation_deg);
  property->SetColor(rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
  renderer->AddActor2D(actor);
}

}  // namespace

Rgb CorrelationColour(double rho) {
  const double t = std::clamp(std::abs(rho), 0.0, 1.0);
  const Rgb& end = rho < 0.0 ? kNegative : kPositive;
  Rgb out;
  for (int k = 0; k < 3; ++k) out[k] = static_cast<unsigned char>(std::lround(255 + t * (end[k] - 255)));
  return out;
}

Status RenderCorrelationHeatmap(const ReportInput& input, const std::string& png_path,
                                nlohmann::json* summary) {
  const int n = static_cast<int>(input.estimated_names.size());
  if (n == 0 || input.correlation.rows() != n) {
    return Status::Error(png_path + ": result.json has no correlation matrix of the estimates");
  }
  const double cell = std::clamp(880.0 / n, 4.0, 40.0);
  const double grid = cell * n;
  const int height = static_cast<int>(grid) + kLabelSpace + 70;
  const double x0 = kLabelSpace;
  const double y_top = height - 60 - kLabelSpace;  // top edge of the grid
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  Quads quads;
  int strong = 0;
  nlohmann::json strong_pairs = nlohmann::json::array();
  const int label_size = static_cast<int>(std::clamp(cell * 0.55, 7.0, 13.0));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double rho = input.correlation(i, j);
      const double left = x0 + j * cell;
      const double top = y_top - i * cell;
      quads.Add(left, top - cell, left + cell, top, CorrelationColour(rho));
      if (i != j && std::abs(rho) > kStrongCorrelation) {
        AddText(renderer, left + 0.5 * cell, top - 0.5 * cell, FixedText(rho, 2),
                std::max(6, label_size - 3), VTK_TEXT_CENTERED, 0.0, {255, 255, 255});
        if (j > i) {
          ++strong;
          strong_pairs.push_back({input.estimated_names[i], input.estimated_names[j], rho});
        }
      }
    }
    AddText(renderer, x0 - 6, y_top - (i + 0.5) * cell, input.estimated_names[i], label_size,
            VTK_TEXT_RIGHT, 0.0);
    AddText(renderer, x0 + (i + 0.5) * cell, y_top + 6, input.estimated_names[i], label_size,
            VTK_TEXT_LEFT, 90.0);
  }
  // Colour bar: rho from -1 (bottom) to +1 (top), right of the grid.
  const double bar_left = x0 + grid + 40;
  const double bar_bottom = y_top - grid;
  const int steps = 100;
  for (int k = 0; k < steps; ++k) {
    const double rho = -1.0 + 2.0 * (k + 0.5) / steps;
    quads.Add(bar_left, bar_bottom + grid * k / steps, bar_left + 24,
              bar_bottom + grid * (k + 1) / steps, CorrelationColour(rho));
  }
  for (const double rho : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
    AddText(renderer, bar_left + 30, bar_bottom + grid * (rho + 1.0) / 2.0, FixedText(rho, 1), 13,
            VTK_TEXT_LEFT, 0.0);
  }
  AddText(renderer, bar_left + 12, bar_bottom + grid + 18, "rho", 14, VTK_TEXT_CENTERED, 0.0);
  quads.AddTo(renderer);
  AddScreenText(renderer, 14, height - 32,
                "correlation of the " + std::to_string(n) + " estimated parameters; |rho| > 0.9 "
                "written in the cell (" + std::to_string(strong) + " pair(s))",
                {25, 25, 25}, 19);

  const vtkSmartPointer<vtkRenderWindow> window = FigureWindow(kWidth, height);
  window->AddRenderer(renderer);
  ROBOCAL_RETURN_IF_ERROR(WriteWindowPng(window, png_path));
  (*summary)["parameters"] = n;
  (*summary)["strong_pairs"] = strong_pairs;
  return Status::Ok();
}

}  // namespace robocal::report
