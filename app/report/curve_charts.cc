#include "curve_charts.h"

#include <algorithm>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPlotLine.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

#include "chart_helpers.h"

namespace robocal::report {

Status RenderCurvePanels(const std::string& title, const std::vector<CurvePanel>& panels,
                         const std::string& png_path) {
  size_t points = 0;
  for (const CurvePanel& panel : panels) {
    for (const CurveSeries& series : panel.series) points += series.xs.size();
  }
  if (panels.empty() || points == 0) return Status::Error(png_path + ": no curve to draw");
  const int height = 560;
  vtkNew<vtkContextView> view;
  SetUpContextView(view, 1280, height);
  vtkNew<vtkChartMatrix> matrix;
  view->GetScene()->AddItem(matrix);
  matrix->SetSize(vtkVector2i(static_cast<int>(panels.size()), 1));
  matrix->SetBorders(60, 50, 20, 70);
  matrix->SetGutter(vtkVector2f(80.0f, 40.0f));
  for (size_t k = 0; k < panels.size(); ++k) {
    const CurvePanel& panel = panels[k];
    auto* chart = vtkChartXY::SafeDownCast(matrix->GetChart(vtkVector2i(static_cast<int>(k), 0)));
    chart->SetTitle(panel.title);
    chart->GetTitleProperties()->SetFontSize(15);
    chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(panel.x_title);
    chart->GetAxis(vtkAxis::LEFT)->SetTitle(panel.y_title);
    chart->SetShowLegend(true);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::LEFT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
    for (const CurveSeries& series : panel.series) {
      if (series.xs.empty() || series.xs.size() != series.ys.size()) continue;
      vtkNew<vtkTable> table;
      vtkNew<vtkDoubleArray> xs;
      xs->SetName("x");
      vtkNew<vtkDoubleArray> ys;
      ys->SetName(series.name.c_str());
      table->AddColumn(xs);
      table->AddColumn(ys);
      table->SetNumberOfRows(static_cast<vtkIdType>(series.xs.size()));
      for (size_t j = 0; j < series.xs.size(); ++j) {
        table->SetValue(static_cast<vtkIdType>(j), 0, series.xs[j]);
        table->SetValue(static_cast<vtkIdType>(j), 1, series.ys[j]);
      }
      auto* line = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
      line->SetInputData(table, 0, 1);
      line->SetColor(series.colour[0], series.colour[1], series.colour[2], 255);
      line->SetWidth(2.5f);
      line->SetMarkerStyle(vtkPlotPoints::CIRCLE);
      line->SetMarkerSize(8.0f);
      line->SetLabel(series.name);
    }
  }
  AddViewTitle(view, title, height);
  return WriteViewPng(view, png_path);
}

}  // namespace robocal::report
