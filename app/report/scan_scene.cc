#include "scan_scene.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "cell_geometry.h"
#include "robocal/plugin_context.h"
#include "robocal/point_cloud_io.h"
#include "robocal/surface_index.h"
#include "robocal/surface_target_index.h"

namespace robocal::report {
namespace {

// A point is on its face when its nearest surface point is its foot on the
// face's plane (to this tolerance, m).
constexpr double kOnFaceTolerance = 1e-5;

// Every `stride`-th index so that at most `most` of `n` remain.
int Stride(size_t n, int most) {
  return std::max(1, static_cast<int>((n + most - 1) / static_cast<size_t>(most)));
}

// The sensor's interior values i (parameters "camera.<name>") for g(m, i).
std::vector<double> SensorIntrinsics(const PointSensor& sensor, const ReportInput& input) {
  std::map<std::string, double> values;
  for (const ParameterRow& row : input.parameters) values[row.name] = row.value;
  std::vector<double> intrinsics;
  for (const ParameterInfo& info : sensor.Parameters()) {
    const auto it = values.find("camera." + info.name);
    intrinsics.push_back(it == values.end() ? 0.0 : it->second);
  }
  return intrinsics;
}

// Half-angles of the field of view and the median depth of the points in s
// that lie in front of the sensor.
void SetFrustumFromScan(const std::vector<Eigen::Vector3d>& points_s, ScanScene* scans) {
  std::vector<double> depths;
  double tan_x = 0.0, tan_y = 0.0;
  for (const Eigen::Vector3d& p : points_s) {
    if (p.z() <= 0.0) continue;
    tan_x = std::max(tan_x, std::abs(p.x() / p.z()));
    tan_y = std::max(tan_y, std::abs(p.y() / p.z()));
    depths.push_back(p.z());
  }
  if (depths.empty()) return;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  scans->half_fov_x = std::atan(tan_x);
  scans->half_fov_y = std::atan(tan_y);
  scans->depth_m = depths[depths.size() / 2];
}

}  // namespace

void AddScanScene(const Dataset& dataset, ReportInput* input) {
  ScanScene scans;
  StatusOr<std::unique_ptr<SurfaceTarget>> target = CreateDatasetSurfaceTarget(dataset);
  if (!target.ok()) {
    input->notes.push_back("CAD object not drawn: " + target.message());
    return;
  }
  scans.target = dataset.target.plugin;
  scans.vertices_w = (*target)->Vertices();
  scans.triangles = (*target)->Triangles();
  scans.triangle_used.assign(scans.triangles.size(), false);
  for (const SurfaceFace& face : (*target)->Faces()) {
    for (const int triangle : face.triangles) {
      scans.triangle_used[triangle] = face.used_for_calibration;
    }
  }
  const SurfaceIndex index = MakeSurfaceIndex(**target);
  // The nearest face of all: a point on a face the conditions do not use
  // (e.g. the wedge's base) is no residual, even when a used face is near.
  SurfaceIndex::ClosestOptions closest;
  closest.used_faces_only = false;
  closest.max_distance = scans.max_distance_m;
  std::vector<bool> face_used;
  for (const SurfaceFace& face : (*target)->Faces()) face_used.push_back(face.used_for_calibration);

  StatusOr<std::unique_ptr<PointSensor>> sensor = DatasetPointSensor(dataset);
  if (!sensor.ok()) {
    input->notes.push_back("scans not drawn: " + sensor.message());
    input->scans = std::move(scans);
    return;
  }
  const std::vector<double> intrinsics = SensorIntrinsics(**sensor, *input);

  std::vector<const Capture*> dataset_captures;
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) dataset_captures.push_back(&capture);
  }
  const int drawn = CaptureToDrawRobotAt(*input) >= 0 ? CaptureToDrawRobotAt(*input) : 0;
  for (size_t k = 0; k < input->captures.size(); ++k) {
    const CaptureScene& capture = input->captures[k];
    if (capture.index < 0 || capture.index >= static_cast<int>(dataset_captures.size()) ||
        capture.station >= static_cast<int>(input->stations.size())) {
      continue;
    }
    const std::string& file = dataset_captures[capture.index]->cloud_file;
    StatusOr<std::vector<Eigen::Vector3d>> measured = ReadPointCloud(file);
    if (!measured.ok()) {
      input->notes.push_back("scan not shown: " + measured.message());
      continue;
    }
    ++scans.scans_read;
    scans.cloud_points += static_cast<int>(measured->size());
    std::vector<Eigen::Vector3d> points_s;
    points_s.reserve(measured->size());
    for (const Eigen::Vector3d& m : *measured) {
      Eigen::Vector3d p_s;
      (*sensor)->CorrectPoint(intrinsics.data(), m, &p_s, nullptr, nullptr);
      points_s.push_back(p_s);
    }
    const Rigid3d T_w_s = input->stations[capture.station].T_b_w.Inverse() * capture.T_b_s;
    const int stride = Stride(points_s.size(), kMaxResidualPointsPerScan);
    for (size_t i = 0; i < points_s.size(); i += stride) {
      const Eigen::Vector3d p_w = T_w_s * points_s[i];
      const std::optional<SurfaceIndex::ClosestHit> hit = index.Closest(p_w, closest);
      // Only points whose foot on the plane lies on the face: a point beside
      // the object (e.g. on a table) whose nearest surface point is an edge
      // is not on the face, whatever its plane distance.
      if (!hit || !face_used[hit->face] ||
          hit->distance > std::abs(hit->plane_distance) + kOnFaceTolerance) {
        continue;
      }
      scans.residual_points.push_back(
          {capture.index, capture.station, hit->face, p_w, hit->plane_distance});
    }
    if (static_cast<int>(k) == drawn) {
      scans.drawn_capture = static_cast<int>(k);
      SetFrustumFromScan(points_s, &scans);
      const int draw_stride = Stride(points_s.size(), kMaxDrawnScanPoints);
      for (size_t i = 0; i < points_s.size(); i += draw_stride) {
        scans.drawn_scan_b.push_back(capture.T_b_s * points_s[i]);
      }
    }
  }
  if (scans.scans_read == 0) input->notes.push_back("no scan could be read: no scan drawn");
  input->scans = std::move(scans);
}

}  // namespace robocal::report
