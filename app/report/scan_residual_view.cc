#include "scan_residual_view.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>
#include <vtkCamera.h>
#include <vtkLookupTable.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

#include "correlation_heatmap.h"
#include "scene_primitives.h"
#include "vtk_output.h"

namespace robocal::report {
namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 960;
constexpr Rgb kMeshGrey = {215, 215, 215};
constexpr Rgb kTextGrey = {25, 25, 25};
constexpr int kBarColours = 64;

double Rms(const std::vector<ScanResidualPoint>& points) {
  double sum = 0.0;
  for (const ScanResidualPoint& point : points) sum += point.distance_m * point.distance_m;
  return points.empty() ? 0.0 : std::sqrt(sum / points.size());
}

// The colour bar: the same diverging scale, labelled in mm.
void AddColourBar(vtkRenderer* renderer, double range_m) {
  vtkNew<vtkLookupTable> table;
  table->SetNumberOfTableValues(kBarColours);
  table->SetRange(-range_m * 1e3, range_m * 1e3);
  for (int k = 0; k < kBarColours; ++k) {
    const double d = range_m * (2.0 * (k + 0.5) / kBarColours - 1.0);
    const Rgb rgb = ResidualColour(d, range_m);
    table->SetTableValue(k, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, 1.0);
  }
  table->Build();
  vtkNew<vtkScalarBarActor> bar;
  bar->SetLookupTable(table);
  bar->SetTitle("d [mm]");
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%+.2f");
  bar->SetPosition(0.88, 0.15);
  bar->SetWidth(0.1);
  bar->SetHeight(0.7);
  bar->UnconstrainedFontSizeOn();
  for (vtkTextProperty* text : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()}) {
    text->SetColor(0.1, 0.1, 0.1);
    text->SetFontSize(16);
    text->BoldOff();
    text->ItalicOff();
    text->ShadowOff();
  }
  renderer->AddActor2D(bar);
}

// Mean direction from the object towards the sensors, in w (z of w when
// unknown).
Eigen::Vector3d MeanViewDirection_w(const ReportInput& input) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const CaptureScene& capture : input.captures) {
    if (capture.station < 0 || capture.station >= static_cast<int>(input.stations.size())) continue;
    const Eigen::Vector3d p_w =
        input.stations[capture.station].T_b_w.Inverse() * capture.T_b_s.translation;
    if (p_w.norm() > 0.0) sum += p_w.normalized();
  }
  return sum.norm() > 1e-6 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d::UnitZ();
}

}  // namespace

double ResidualColourRange(const std::vector<ScanResidualPoint>& points) {
  return std::max(1e-4, 3.0 * Rms(points));
}

Rgb ResidualColour(double distance_m, double range_m) {
  return CorrelationColour(std::clamp(distance_m / range_m, -1.0, 1.0));
}

Status RenderScanResiduals(const ReportInput& input, const std::string& png_path,
                           nlohmann::json* summary) {
  if (!input.scans || input.scans->residual_points.empty()) {
    return Status::Error(png_path + ": no scan point lies on a face of the object used by the "
                         "calibration (within 10 mm) under the calibrated model");
  }
  const ScanScene& scans = *input.scans;
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  const vtkSmartPointer<vtkRenderWindow> window = FigureWindow(kWidth, kHeight);
  window->AddRenderer(renderer);

  // The object a little behind the points (along the view), so that the
  // points on its faces are not hidden by them.
  const Eigen::Vector3d towards_viewer = MeanViewDirection_w(input);
  const Eigen::Vector3d behind = -0.002 * towards_viewer;
  Polygons mesh;
  for (const Eigen::Vector3i& t : scans.triangles) {
    mesh.Add({scans.vertices_w[t[0]] + behind, scans.vertices_w[t[1]] + behind,
              scans.vertices_w[t[2]] + behind},
             kMeshGrey);
  }
  renderer->AddActor(mesh.MakeActor(/*lit=*/true));

  const double range = ResidualColourRange(scans.residual_points);
  PointSet points;
  std::vector<int> captures;
  for (const ScanResidualPoint& point : scans.residual_points) {
    points.Add(point.p_w, ResidualColour(point.distance_m, range));
    captures.push_back(point.capture);
  }
  std::sort(captures.begin(), captures.end());
  const int scan_count =
      static_cast<int>(std::unique(captures.begin(), captures.end()) - captures.begin());
  renderer->AddActor(points.MakeActor(3.0));
  AddColourBar(renderer, range);

  const double rms = Rms(scans.residual_points);
  std::ostringstream title;
  title.precision(3);
  title << "signed point-to-plane residual d in the object frame: " << points.size()
        << " points of " << scan_count << " scans, RMS " << rms * 1e3 << " mm";
  AddScreenText(renderer, 12, kHeight - 34, title.str(), kTextGrey, 20);
  std::ostringstream legend;
  legend.precision(3);
  legend << "blue: behind the face (d < 0), red: in front (d > 0); scale +-" << range * 1e3
         << " mm (3 RMS); grey: the CAD object; points within "
         << scans.max_distance_m * 1e3 << " mm of a used face";
  AddScreenText(renderer, 14, 20, legend.str(), kTextGrey, 16);

  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0, 0, 0);
  camera->SetPosition(towards_viewer.x(), towards_viewer.y(), towards_viewer.z());
  // Any up that is not the view direction: z of w, else y.
  const Eigen::Vector3d up =
      std::abs(towards_viewer.z()) < 0.95 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  camera->SetViewUp(up.x(), up.y(), up.z());
  renderer->ResetCamera();
  camera->Zoom(1.1);
  renderer->ResetCameraClippingRange();

  ROBOCAL_RETURN_IF_ERROR(WriteWindowPng(window, png_path));
  (*summary)["points"] = points.size();
  (*summary)["scans"] = scan_count;
  (*summary)["rms_distance_mm"] = rms * 1e3;
  (*summary)["colour_range_mm"] = range * 1e3;
  (*summary)["max_distance_mm"] = scans.max_distance_m * 1e3;
  return Status::Ok();
}

}  // namespace robocal::report
