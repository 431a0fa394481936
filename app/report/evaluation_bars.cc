#include "evaluation_bars.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>
#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPlot.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

#include "chart_helpers.h"

namespace robocal::report {
namespace {

constexpr Rgb kNominalGrey = {127, 127, 127};
constexpr Rgb kCalibratedGreen = {44, 160, 44};

void AddBar(vtkChartXY* chart, double x, double value, const std::string& label, const Rgb& rgb) {
  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> xs;
  xs->SetName("x");
  vtkNew<vtkDoubleArray> ys;
  ys->SetName(label.c_str());
  table->AddColumn(xs);
  table->AddColumn(ys);
  table->SetNumberOfRows(1);
  table->SetValue(0, 0, x);
  table->SetValue(0, 1, value);
  vtkPlot* bar = chart->AddPlot(vtkChart::BAR);
  bar->SetInputData(table, 0, 1);
  bar->SetColor(rgb[0], rgb[1], rgb[2], 255);
  bar->SetLabel(label);
}

}  // namespace

Status RenderEvaluationBars(const ReportInput& input, const std::string& png_path,
                            nlohmann::json* summary) {
  const EvaluationRow* nominal = nullptr;
  const EvaluationRow* calibrated = nullptr;
  for (const EvaluationRow& row : input.evaluation) {
    if (row.model == "nominal") nominal = &row;
    if (row.model == "calibrated") calibrated = &row;
  }
  if (nominal == nullptr || calibrated == nullptr) {
    return Status::Error(png_path + ": no evaluation (evaluation.json of `robocal evaluate`)");
  }
  struct Metric {
    const char* name;
    const char* unit;
    double scale;
    double EvaluationRow::*field;
  };
  const Metric metrics[3] = {{"E_RMS", calibrated->E_RMS_unit.c_str(), 1.0, &EvaluationRow::E_RMS},
                             {"E_T", "mm", 1e3, &EvaluationRow::E_T_m},
                             {"E_R", "deg", 180.0 / M_PI, &EvaluationRow::E_R_rad}};
  const int height = 600;
  vtkNew<vtkContextView> view;
  SetUpContextView(view, 1280, height);
  vtkNew<vtkChartMatrix> matrix;
  view->GetScene()->AddItem(matrix);
  matrix->SetSize(vtkVector2i(3, 1));
  matrix->SetBorders(60, 50, 20, 70);
  matrix->SetGutter(vtkVector2f(80.0f, 40.0f));
  nlohmann::json values = nlohmann::json::object();
  for (int k = 0; k < 3; ++k) {
    auto* chart = vtkChartXY::SafeDownCast(matrix->GetChart(vtkVector2i(k, 0)));
    const Metric& metric = metrics[k];
    const double before = metric.scale * (nominal->*metric.field);
    const double after = metric.scale * (calibrated->*metric.field);
    AddBar(chart, 1.0, before, "nominal", kNominalGrey);
    AddBar(chart, 2.0, after, "calibrated", kCalibratedGreen);
    chart->SetTitle(std::string("mean ") + metric.name + ": " + FixedText(before, 3) + " -> " +
                    FixedText(after, 3) + " " + metric.unit);
    chart->GetTitleProperties()->SetFontSize(15);
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> labels;
    ticks->InsertNextValue(1.0);
    labels->InsertNextValue("nominal");
    ticks->InsertNextValue(2.0);
    labels->InsertNextValue("calibrated");
    vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
    bottom->SetCustomTickPositions(ticks, labels);
    bottom->SetBehavior(vtkAxis::FIXED);
    bottom->SetRange(0.3, 2.7);
    bottom->SetTitle("model");
    vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
    left->SetBehavior(vtkAxis::FIXED);
    left->SetRange(0.0, 1.15 * std::max({before, after, 1e-12}));
    left->SetTitle(std::string(metric.name) + " [" + metric.unit + "]");
    chart->SetShowLegend(true);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
    values[metric.name] = {{"nominal", before}, {"calibrated", after}, {"unit", metric.unit}};
  }
  AddViewTitle(view,
               "evaluation on " + std::to_string(calibrated->poses) +
                   " poses: nominal vs calibrated model (paper Section 7.1)",
               height);
  ROBOCAL_RETURN_IF_ERROR(WriteViewPng(view, png_path));
  (*summary)["metrics"] = values;
  return Status::Ok();
}

}  // namespace robocal::report
