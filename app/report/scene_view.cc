#include "scene_view.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>
#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "vtk_output.h"

namespace robocal::report {
namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 960;
// Used when the field of view is unknown (no camera.c / sx / sy or image size).
constexpr double kDefaultHalfFov = 0.4;  // rad

const unsigned char kStationColours[][3] = {
    {31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40}, {148, 103, 189}, {140, 86, 75}};

const unsigned char* StationColour(int station) {
  return kStationColours[static_cast<size_t>(std::max(station, 0)) % 6];
}

// Line segments with one colour per segment.
class Lines {
 public:
  void Add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const unsigned char* rgb) {
    const vtkIdType ia = points_->InsertNextPoint(a.data());
    const vtkIdType ib = points_->InsertNextPoint(b.data());
    const vtkIdType ids[2] = {ia, ib};
    cells_->InsertNextCell(2, ids);
    colours_->InsertNextTypedTuple(rgb);
  }

  vtkNew<vtkActor> MakeActor(double width) {
    colours_->SetNumberOfComponents(3);
    vtkNew<vtkPolyData> data;
    data->SetPoints(points_);
    data->SetLines(cells_);
    data->GetCellData()->SetScalars(colours_);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(data);
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetLineWidth(static_cast<float>(width));
    return actor;
  }

  Lines() { colours_->SetNumberOfComponents(3); }

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> cells_;
  vtkNew<vtkUnsignedCharArray> colours_;
};

const unsigned char kRed[3] = {220, 30, 30};
const unsigned char kGreen[3] = {30, 170, 30};
const unsigned char kBlue[3] = {30, 30, 220};
const unsigned char kGrey[3] = {90, 90, 90};

// The axes of frame f drawn in b: origin T_b_f * 0, x red, y green, z blue.
void AddFrame(const Rigid3d& T_b_f, double length, Lines* lines) {
  const Eigen::Vector3d origin = T_b_f.translation;
  lines->Add(origin, T_b_f * Eigen::Vector3d(length, 0, 0), kRed);
  lines->Add(origin, T_b_f * Eigen::Vector3d(0, length, 0), kGreen);
  lines->Add(origin, T_b_f * Eigen::Vector3d(0, 0, length), kBlue);
}

void AddLabel(vtkRenderer* renderer, const Eigen::Vector3d& p_b, const std::string& text) {
  vtkNew<vtkBillboardTextActor3D> label;
  label->SetInput(text.c_str());
  label->SetPosition(p_b.x(), p_b.y(), p_b.z());
  label->GetTextProperty()->SetFontSize(20);
  label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  renderer->AddActor(label);
}

// Size of the scene (m): largest distance of any drawn point from the base.
double SceneRadius(const ReportInput& input) {
  double radius = 0.2;
  for (const StationScene& station : input.stations) {
    radius = std::max(radius, station.T_b_w.translation.norm());
  }
  for (const CaptureScene& capture : input.captures) {
    radius = std::max(radius, capture.T_b_s.translation.norm());
  }
  return radius;
}

}  // namespace

Status RenderScene(const ReportInput& input, const std::string& png_path, nlohmann::json* summary) {
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(kWidth, kHeight);
  window->AddRenderer(renderer);

  const double radius = SceneRadius(input);
  const double axis_length = 0.15 * radius;
  Lines frames;
  Lines outlines;
  Lines frusta;
  vtkNew<vtkPoints> control_points;
  vtkNew<vtkCellArray> control_vertices;

  AddFrame(Rigid3d::Identity(), axis_length, &frames);
  AddLabel(renderer, Eigen::Vector3d(0, 0, -0.08 * radius), "base b");

  int drawn_control_points = 0;
  for (size_t l = 0; l < input.stations.size(); ++l) {
    const StationScene& station = input.stations[l];
    const int colour_index = static_cast<int>(l);
    AddFrame(station.T_b_w, 0.6 * axis_length, &frames);
    AddLabel(renderer, station.T_b_w * Eigen::Vector3d(0, 0, 0.05 * radius),
             "w" + std::to_string(l));
    if (station.plate_extent_w) {
      const Eigen::Vector4d& e = *station.plate_extent_w;
      const Eigen::Vector3d corners_w[4] = {{e[0], e[2], 0}, {e[1], e[2], 0}, {e[1], e[3], 0},
                                            {e[0], e[3], 0}};
      for (int k = 0; k < 4; ++k) {
        outlines.Add(station.T_b_w * corners_w[k], station.T_b_w * corners_w[(k + 1) % 4],
                     StationColour(colour_index));
      }
    }
    for (const Eigen::Vector3d& p_w : station.control_points_w) {
      const Eigen::Vector3d p_b = station.T_b_w * p_w;
      const vtkIdType id = control_points->InsertNextPoint(p_b.data());
      control_vertices->InsertNextCell(1, &id);
      ++drawn_control_points;
    }
  }

  // Frustum of capture j: apex at the projection centre, edges to the image
  // corners at depth d in s: p_s = (+-tan(hx) d, +-tan(hy) d, d).
  const bool fov_known = input.camera.half_fov_x && input.camera.half_fov_y;
  const double tan_x = std::tan(fov_known ? *input.camera.half_fov_x : kDefaultHalfFov);
  const double tan_y = std::tan(fov_known ? *input.camera.half_fov_y : kDefaultHalfFov * 0.8);
  const double depth = 0.12 * radius;
  for (const CaptureScene& capture : input.captures) {
    const unsigned char* colour = StationColour(capture.station);
    const Eigen::Vector3d apex = capture.T_b_s.translation;
    Eigen::Vector3d corners_b[4];
    const double sx[4] = {-1, 1, 1, -1};
    const double sy[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d corner_s(sx[k] * tan_x * depth, sy[k] * tan_y * depth, depth);
      corners_b[k] = capture.T_b_s * corner_s;
    }
    for (int k = 0; k < 4; ++k) {
      frusta.Add(apex, corners_b[k], colour);
      frusta.Add(corners_b[k], corners_b[(k + 1) % 4], colour);
    }
    // Image "up" (-y of s) marked by a short tick on the top edge.
    const Eigen::Vector3d top_mid = 0.5 * (corners_b[0] + corners_b[1]);
    frusta.Add(top_mid, capture.T_b_s * Eigen::Vector3d(0, -1.4 * tan_y * depth, depth), kGrey);
  }

  renderer->AddActor(frames.MakeActor(4.0));
  renderer->AddActor(outlines.MakeActor(3.0));
  renderer->AddActor(frusta.MakeActor(1.5));
  if (drawn_control_points > 0) {
    vtkNew<vtkPolyData> data;
    data->SetPoints(control_points);
    data->SetVerts(control_vertices);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(data);
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetPointSize(3.0f);
    actor->GetProperty()->SetColor(0.15, 0.15, 0.15);
    renderer->AddActor(actor);
  }

  std::ostringstream title;
  title << "robocal scene: base frame b (x red, y green, z blue), " << input.stations.size()
        << " object placement(s), " << input.captures.size() << " camera pose(s)";
  if (!fov_known && !input.captures.empty()) title << " [field of view unknown: frusta nominal]";
  vtkNew<vtkTextActor> caption;
  caption->SetInput(title.str().c_str());
  caption->SetDisplayPosition(12, kHeight - 34);
  caption->GetTextProperty()->SetFontSize(18);
  caption->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  renderer->AddActor2D(caption);

  // View from the front-right, above: z of b up on the screen.
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0, 0, 0);
  camera->SetPosition(2.2 * radius, -2.6 * radius, 1.8 * radius);
  camera->SetViewUp(0, 0, 1);
  renderer->ResetCamera();
  camera->Zoom(1.1);

  ROBOCAL_RETURN_IF_ERROR(WriteWindowPng(window, png_path));
  (*summary)["stations"] = input.stations.size();
  (*summary)["camera_poses"] = input.captures.size();
  (*summary)["control_points"] = drawn_control_points;
  (*summary)["field_of_view_known"] = fov_known;
  return Status::Ok();
}

}  // namespace robocal::report
