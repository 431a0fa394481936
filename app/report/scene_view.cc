#include "scene_view.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>
#include <vtkCamera.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include "cell_geometry.h"
#include "scene_primitives.h"
#include "vtk_output.h"

namespace robocal::report {
namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 960;
// Used when the field of view is unknown (no camera.c / sx / sy or image size).
constexpr double kDefaultHalfFov = 0.4;  // rad

constexpr Rgb kLinkGrey = {150, 155, 165};
constexpr Rgb kJointCyan = {23, 190, 207};
constexpr Rgb kTextGrey = {25, 25, 25};
constexpr Rgb kUnusedFaceGrey = {205, 205, 205};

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

// Station colour mixed with white: the fill of the plate.
Rgb Lighter(const Rgb& rgb, double white) {
  Rgb out;
  for (int k = 0; k < 3; ++k) out[k] = static_cast<unsigned char>(rgb[k] + white * (255 - rgb[k]));
  return out;
}

struct CellCounts {
  int stations = 0;
  int camera_poses = 0;
  int control_points = 0;
  int robot_joints = 0;  // 0: robot not drawn
  int robot_capture = -1;
  bool fov_known = false;
  int mesh_triangles = 0;  // 3D sensors: CAD triangles drawn per station
  int scan_points = 0;     // 3D sensors: points of the drawn scan
  int scan_capture = -1;
};

// 3D sensors: the CAD object at every calibrated station pose, p_b = T_b_w,l
// p_w (the faces the conditions use in the station colour, the others grey),
// and one scan, p_b = T_b_s,j p_s (kScanMagenta).
void AddScanObjects(const ReportInput& input, vtkRenderer* renderer, CellCounts* counts) {
  const ScanScene& scans = *input.scans;
  Polygons mesh;
  for (size_t l = 0; l < input.stations.size(); ++l) {
    const Rigid3d& T_b_w = input.stations[l].T_b_w;
    const Rgb used = Lighter(StationColour(static_cast<int>(l)), 0.3);
    for (size_t k = 0; k < scans.triangles.size(); ++k) {
      const Eigen::Vector3i& t = scans.triangles[k];
      mesh.Add({T_b_w * scans.vertices_w[t[0]], T_b_w * scans.vertices_w[t[1]],
                T_b_w * scans.vertices_w[t[2]]},
               scans.triangle_used[k] ? used : kUnusedFaceGrey);
    }
  }
  counts->mesh_triangles = static_cast<int>(scans.triangles.size());
  renderer->AddActor(mesh.MakeActor(/*lit=*/true));
  if (scans.drawn_capture < 0) return;
  PointSet scan;
  for (const Eigen::Vector3d& p_b : scans.drawn_scan_b) scan.Add(p_b, kScanMagenta);
  counts->scan_points = scan.size();
  counts->scan_capture = input.captures[scans.drawn_capture].index;
  renderer->AddActor(scan.MakeActor(1.5));
}

// The robot at capture `capture`: links o_{i-1} -> o_i as tubes, joint axis
// i as a cylinder along z_{i-1} centred at o_{i-1}, flange and sensor frames.
void AddRobot(const ReportInput& input, const CaptureScene& capture, double radius,
              vtkRenderer* renderer, Lines* frames) {
  const SystemState& state = *input.state;
  const std::vector<Rigid3d> T_b_i = JointFrames(state.robot, state.offsets, *capture.joints);
  Lines links;
  Lines axes;
  const double axis_half_length = 0.045 * radius;
  for (size_t i = 1; i < T_b_i.size(); ++i) {
    links.Add(T_b_i[i - 1].translation, T_b_i[i].translation, kLinkGrey);
    const Eigen::Vector3d z = T_b_i[i - 1].rotation.col(2);
    axes.Add(T_b_i[i - 1].translation - axis_half_length * z,
             T_b_i[i - 1].translation + axis_half_length * z, kJointCyan);
  }
  renderer->AddActor(links.MakeTubeActor(0.018 * radius, 16));
  renderer->AddActor(axes.MakeTubeActor(0.03 * radius, 24));
  const Rigid3d& T_b_t = T_b_i.back();
  AddFrame(T_b_t, 0.09 * radius, frames);
  AddFrame(capture.T_b_s, 0.09 * radius, frames);
  // Flange to sensor: the hand-eye offset as a thin grey line.
  frames->Add(T_b_t.translation, capture.T_b_s.translation, kTickGrey);
  AddLabel(renderer, T_b_t * Eigen::Vector3d(0, 0, -0.05 * radius), "flange t", 16);
  AddLabel(renderer, capture.T_b_s * Eigen::Vector3d(0, 0, -0.05 * radius), "sensor s", 16);
}

// `fill_plates`: the plates as filled polygons (the perspective view); the
// top view draws only their outlines and marks, so that a plate above the
// robot does not hide it and the cameras below it.
CellCounts BuildCell(const ReportInput& input, bool fill_plates, vtkRenderer* renderer) {
  CellCounts counts;
  const double radius = SceneRadius(input);
  const double axis_length = 0.15 * radius;
  Lines frames;
  Lines outlines;
  Lines frusta;
  Polygons plates;
  Lines control_marks;

  AddFrame(Rigid3d::Identity(), axis_length, &frames);
  AddLabel(renderer, Eigen::Vector3d(0, 0, -0.08 * radius), "base b");

  for (size_t l = 0; l < input.stations.size(); ++l) {
    const StationScene& station = input.stations[l];
    const Rgb colour = StationColour(static_cast<int>(l));
    AddFrame(station.T_b_w, 0.6 * axis_length, &frames);
    AddLabel(renderer, station.T_b_w * Eigen::Vector3d(0, 0, 0.05 * radius), "w" + std::to_string(l));
    if (station.plate_extent_w) {
      const Eigen::Vector4d& e = *station.plate_extent_w;
      const Eigen::Vector3d corners_w[4] = {{e[0], e[2], 0}, {e[1], e[2], 0}, {e[1], e[3], 0},
                                            {e[0], e[3], 0}};
      std::vector<Eigen::Vector3d> corners_b;
      for (int k = 0; k < 4; ++k) {
        corners_b.push_back(station.T_b_w * corners_w[k]);
        outlines.Add(station.T_b_w * corners_w[k], station.T_b_w * corners_w[(k + 1) % 4], colour);
      }
      if (fill_plates) plates.Add(corners_b, Lighter(colour, 0.75));
    }
    // Control points as small crosses just above the plate (they stay
    // visible on the fill from either side).
    const double mark = 0.004 * radius;
    for (const Eigen::Vector3d& p_w : station.control_points_w) {
      for (const double side : {-1.0, 1.0}) {
        const Eigen::Vector3d lift(0, 0, side * 0.001 * radius);
        control_marks.Add(station.T_b_w * (p_w + lift + Eigen::Vector3d(-mark, 0, 0)),
                          station.T_b_w * (p_w + lift + Eigen::Vector3d(mark, 0, 0)), kTextGrey);
      }
      ++counts.control_points;
    }
  }
  counts.stations = static_cast<int>(input.stations.size());
  if (input.scans) AddScanObjects(input, renderer, &counts);

  // Frustum of capture j: apex at the projection centre, edges to the image
  // corners at depth d in s: p_s = (+-tan(hx) d, +-tan(hy) d, d).
  // A 3D sensor's frustum spans its drawn scan (a point sensor has no focal length).
  counts.fov_known = input.camera.half_fov_x && input.camera.half_fov_y;
  double tan_x = std::tan(counts.fov_known ? *input.camera.half_fov_x : kDefaultHalfFov);
  double tan_y = std::tan(counts.fov_known ? *input.camera.half_fov_y : kDefaultHalfFov * 0.8);
  double depth = 0.12 * radius;
  if (input.scans && input.scans->depth_m > 0.0) {
    counts.fov_known = true;
    tan_x = std::tan(input.scans->half_fov_x);
    tan_y = std::tan(input.scans->half_fov_y);
  }
  for (const CaptureScene& capture : input.captures) {
    const Rgb colour = StationColour(capture.station);
    const Eigen::Vector3d apex = capture.T_b_s.translation;
    Eigen::Vector3d corners_b[4];
    const double sx[4] = {-1, 1, 1, -1};
    const double sy[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      corners_b[k] = capture.T_b_s * Eigen::Vector3d(sx[k] * tan_x * depth, sy[k] * tan_y * depth, depth);
    }
    for (int k = 0; k < 4; ++k) {
      frusta.Add(apex, corners_b[k], colour);
      frusta.Add(corners_b[k], corners_b[(k + 1) % 4], colour);
    }
    // Image "up" (-y of s) marked by a short tick on the top edge.
    const Eigen::Vector3d top_mid = 0.5 * (corners_b[0] + corners_b[1]);
    frusta.Add(top_mid, capture.T_b_s * Eigen::Vector3d(0, -1.4 * tan_y * depth, depth), kTickGrey);
  }
  counts.camera_poses = static_cast<int>(input.captures.size());

  const int robot_capture = CaptureToDrawRobotAt(input);
  if (robot_capture >= 0) {
    AddRobot(input, input.captures[robot_capture], radius, renderer, &frames);
    counts.robot_joints = input.state->robot.NumJoints();
    counts.robot_capture = input.captures[robot_capture].index;
  }

  renderer->AddActor(plates.MakeActor());
  renderer->AddActor(frames.MakeActor(4.0));
  renderer->AddActor(outlines.MakeActor(3.0));
  renderer->AddActor(frusta.MakeActor(1.5));
  if (control_marks.size() > 0) renderer->AddActor(control_marks.MakeActor(1.0));

  // Legend: one line per station in its colour, then what the colours mean.
  const std::string sensor = input.scans ? "sensor" : "camera";
  int y = 20;
  if (counts.scan_points > 0) {
    AddScreenText(renderer, 14, y,
                  "scan of capture " + std::to_string(counts.scan_capture) + " (" +
                      std::to_string(counts.scan_points) +
                      " points, magenta) through the calibrated chain; object faces used by "
                      "the calibration in the station colour, the others grey",
                  kTextGrey, 17);
    y += 24;
  }
  for (int l = counts.stations - 1; l >= 0; --l) {
    int poses = 0;
    for (const CaptureScene& capture : input.captures) poses += capture.station == l ? 1 : 0;
    AddScreenText(renderer, 14, y,
                  "station " + std::to_string(l) + ": object w" + std::to_string(l) + " and " +
                      std::to_string(poses) + " " + sensor + " frusta",
                  StationColour(l), 17);
    y += 24;
  }
  if (counts.robot_joints > 0) {
    AddScreenText(renderer, 14, y,
                  "robot at capture " + std::to_string(counts.robot_capture) +
                      ": links grey, joint axes cyan; frames x red, y green, z blue",
                  kTextGrey, 17);
  } else {
    AddScreenText(renderer, 14, y, "frames x red, y green, z blue (robot not drawn: no joints)",
                  kTextGrey, 17);
  }
  return counts;
}

void SetSummary(const CellCounts& counts, nlohmann::json* summary) {
  (*summary)["stations"] = counts.stations;
  (*summary)["camera_poses"] = counts.camera_poses;
  (*summary)["control_points"] = counts.control_points;
  (*summary)["field_of_view_known"] = counts.fov_known;
  (*summary)["robot_joints"] = counts.robot_joints;
  (*summary)["robot_capture"] = counts.robot_capture;
  if (counts.mesh_triangles > 0) {
    (*summary)["mesh_triangles"] = counts.mesh_triangles;
    (*summary)["scan_capture"] = counts.scan_capture;
    (*summary)["scan_points"] = counts.scan_points;
  }
}

enum class View { kFrontRight, kTop };

Status RenderCell(const ReportInput& input, View view, const std::string& png_path,
                  nlohmann::json* summary) {
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  const vtkSmartPointer<vtkRenderWindow> window = FigureWindow(kWidth, kHeight);
  window->AddRenderer(renderer);

  const CellCounts counts = BuildCell(input, view != View::kTop, renderer);
  std::ostringstream title;
  title << "robot cell" << (view == View::kTop ? " from above (plates as outlines)" : "") << ": "
        << counts.stations << " object placement(s), " << counts.camera_poses
        << (input.scans ? " sensor" : " camera") << " pose(s)";
  if (!counts.fov_known && counts.camera_poses > 0) title << " [field of view unknown: frusta nominal]";
  AddScreenText(renderer, 12, kHeight - 34, title.str(), kTextGrey, 20);

  // The camera looks at the centre of the drawn props from a fixed
  // direction; ResetCamera then moves it back until all of them fit.
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0, 0, 0);
  if (view == View::kTop) {
    camera->SetPosition(0, 0, 1);
    camera->SetViewUp(0, 1, 0);
  } else {
    camera->SetPosition(2.2, -2.6, 1.8);
    camera->SetViewUp(0, 0, 1);
  }
  renderer->ResetCamera();
  camera->Zoom(1.2);
  renderer->ResetCameraClippingRange();

  ROBOCAL_RETURN_IF_ERROR(WriteWindowPng(window, png_path));
  SetSummary(counts, summary);
  return Status::Ok();
}

}  // namespace

Status RenderScene(const ReportInput& input, const std::string& png_path, nlohmann::json* summary) {
  return RenderCell(input, View::kFrontRight, png_path, summary);
}

Status RenderSceneTop(const ReportInput& input, const std::string& png_path,
                      nlohmann::json* summary) {
  return RenderCell(input, View::kTop, png_path, summary);
}

}  // namespace robocal::report
