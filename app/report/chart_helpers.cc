#include "chart_helpers.h"

#include <cmath>
#include <sstream>

#include <vtkBrush.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlotArea.h>
#include <vtkPlotLine.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>

#include "scene_primitives.h"
#include "vtk_output.h"

namespace robocal::report {

void AddProfile(vtkChartXY* chart, const std::vector<ProfileBin>& bins, const std::string& name,
                const Rgb& colour) {
  if (bins.empty()) return;
  vtkNew<vtkTable> table;
  const char* columns[4] = {"x", "mean", "low", "high"};
  for (const char* column : columns) {
    vtkNew<vtkDoubleArray> array;
    array->SetName(column);
    table->AddColumn(array);
  }
  table->SetNumberOfRows(static_cast<vtkIdType>(bins.size()));
  for (size_t k = 0; k < bins.size(); ++k) {
    const vtkIdType row = static_cast<vtkIdType>(k);
    table->SetValue(row, 0, bins[k].x_centre);
    table->SetValue(row, 1, bins[k].mean);
    // The 95 % band of the mean: +-2 std / sqrt(n).
    const double half_width = 2.0 * bins[k].std / std::sqrt(static_cast<double>(bins[k].points));
    table->SetValue(row, 2, bins[k].mean - half_width);
    table->SetValue(row, 3, bins[k].mean + half_width);
  }
  auto* band = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
  band->SetInputData(table);
  band->SetInputArray(0, "x");
  band->SetInputArray(1, "low");
  band->SetInputArray(2, "high");
  band->GetBrush()->SetColor(colour[0], colour[1], colour[2], 60);
  band->SetLabel(name + " +-2 s.e.");
  vtkPlot* line = chart->AddPlot(vtkChart::LINE);
  line->SetInputData(table, 0, 1);
  line->SetColor(colour[0], colour[1], colour[2], 255);
  line->SetWidth(2.5f);
  line->SetLabel(name);
}

void SetUpContextView(vtkContextView* view, int width, int height) {
  UseFigureWindow(view, width, height);
}

void AddViewTitle(vtkContextView* view, const std::string& title, int height) {
  AddScreenText(view->GetRenderer(), 14, height - 30, title, {25, 25, 25}, 19);
}

Status WriteViewPng(vtkContextView* view, const std::string& png_path) {
  return WriteWindowPng(view->GetRenderWindow(), png_path);
}

std::string FixedText(double value, int digits) {
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(digits);
  text << value;
  return text.str();
}

}  // namespace robocal::report
