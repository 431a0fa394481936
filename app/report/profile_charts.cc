#include "profile_charts.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>
#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkNew.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

#include "chart_helpers.h"
#include "residual_profiles.h"

namespace robocal::report {
namespace {

constexpr int kBins = 12;
constexpr Rgb kDxBlue = {31, 119, 180};
constexpr Rgb kDyOrange = {255, 127, 14};

void StyleChart(vtkChartXY* chart, const std::string& title, const std::string& x_title,
                const std::string& y_title) {
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(15);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(x_title);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(y_title);
  chart->GetAxis(vtkAxis::BOTTOM)->GetTitleProperties()->SetFontSize(13);
  chart->GetAxis(vtkAxis::LEFT)->GetTitleProperties()->SetFontSize(13);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart->GetLegend()->GetLabelProperties()->SetFontSize(11);
}

}  // namespace

Status RenderJointResiduals(const ReportInput& input, const std::string& png_path,
                            nlohmann::json* summary) {
  const std::vector<JointProfile> profiles = JointResidualProfiles(input, kBins);
  if (profiles.empty()) {
    return Status::Error(png_path + ": no residual of a capture with known joint readings");
  }
  const int columns = std::min(3, static_cast<int>(profiles.size()));
  const int rows = (static_cast<int>(profiles.size()) + columns - 1) / columns;
  const int width = 1280;
  const int height = 60 + 380 * rows;
  vtkNew<vtkContextView> view;
  SetUpContextView(view, width, height);
  vtkNew<vtkChartMatrix> matrix;
  view->GetScene()->AddItem(matrix);
  matrix->SetSize(vtkVector2i(columns, rows));
  matrix->SetBorders(60, 50, 20, 70);  // left, bottom, right, top px
  matrix->SetGutter(vtkVector2f(70.0f, 70.0f));
  nlohmann::json panels = nlohmann::json::array();
  for (size_t k = 0; k < profiles.size(); ++k) {
    const JointProfile& profile = profiles[k];
    const int column = static_cast<int>(k) % columns;
    const int row = rows - 1 - static_cast<int>(k) / columns;  // matrix row 0 is the bottom
    auto* chart = vtkChartXY::SafeDownCast(matrix->GetChart(vtkVector2i(column, row)));
    const std::string joint = "joint " + std::to_string(profile.joint + 1);
    StyleChart(chart, joint, joint + " reading [" + profile.x_unit + "]", "mean residual [px]");
    AddProfile(chart, profile.dx, "dx", kDxBlue);
    AddProfile(chart, profile.dy, "dy", kDyOrange);
    double largest = 0.0;
    for (const auto* bins : {&profile.dx, &profile.dy}) {
      for (const ProfileBin& bin : *bins) largest = std::max(largest, std::abs(bin.mean));
    }
    panels.push_back({{"joint", profile.joint + 1}, {"bins", profile.dx.size()},
                      {"largest_mean_px", largest}});
  }
  AddViewTitle(view,
               "residuals f(x^) - l against each joint reading: mean per bin (" +
                   std::to_string(kBins) + " bins) with a +-2 standard-error band",
               height);
  ROBOCAL_RETURN_IF_ERROR(WriteViewPng(view, png_path));
  (*summary)["panels"] = panels;
  return Status::Ok();
}

Status RenderRadialProfile(const ReportInput& input, const std::string& png_path,
                           nlohmann::json* summary) {
  if (input.camera.width_px <= 0 || input.camera.height_px <= 0) {
    return Status::Error(png_path + ": image size unknown, no image centre");
  }
  const RadialProfile profile = RadialResidualProfile(input, 2 * kBins);
  if (profile.radial.empty()) {
    return Status::Error(png_path + ": no residual with a known observed position");
  }
  vtkNew<vtkContextView> view;
  SetUpContextView(view, 1280, 720);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  StyleChart(chart,
             "radial profile of the residuals about the image centre (" +
                 std::to_string(input.camera.width_px) + " x " +
                 std::to_string(input.camera.height_px) + " px)",
             "distance r from the image centre [px]", "mean residual component [px]");
  chart->GetTitleProperties()->SetFontSize(18);
  AddProfile(chart, profile.radial, "radial v.(p-c)/r", kDxBlue);
  AddProfile(chart, profile.tangential, "tangential v x (p-c)/r", kDyOrange);
  ROBOCAL_RETURN_IF_ERROR(WriteViewPng(view, png_path));
  double largest = 0.0;
  for (const ProfileBin& bin : profile.radial) largest = std::max(largest, std::abs(bin.mean));
  (*summary)["bins"] = profile.radial.size();
  (*summary)["largest_mean_radial_px"] = largest;
  return Status::Ok();
}

}  // namespace robocal::report
