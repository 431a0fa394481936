#include "global_matching.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <unordered_map>

#include <Eigen/SVD>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace robocal::matching_internal {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Features::Ptr Describe(const Cloud::ConstPtr& cloud, const Normals::ConstPtr& normals, double radius) {
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(cloud);
  fpfh.setInputNormals(normals);
  fpfh.setRadiusSearch(radius);
  Features::Ptr features(new Features);
  fpfh.compute(*features);
  return features;
}

// Drops the points whose normal or descriptor could not be computed.
void KeepFinite(Cloud::Ptr* cloud, Normals::Ptr* normals, Features::Ptr* features) {
  Cloud::Ptr c(new Cloud);
  Normals::Ptr n(new Normals);
  Features::Ptr f(new Features);
  for (size_t i = 0; i < (*cloud)->size(); ++i) {
    const pcl::Normal& normal = (**normals)[i];
    if (!std::isfinite(normal.normal_x) || !std::isfinite(normal.normal_y) ||
        !std::isfinite(normal.normal_z)) {
      continue;
    }
    if (features) {
      bool finite = true;
      for (const float h : (**features)[i].histogram) finite = finite && std::isfinite(h);
      if (!finite) continue;
      f->push_back((**features)[i]);
    }
    c->push_back((**cloud)[i]);
    n->push_back(normal);
  }
  *cloud = c;
  *normals = n;
  if (features) *features = f;
}

}  // namespace

struct GlobalModel::Impl {
  Cloud::Ptr points;
  Features::Ptr features;
};

struct GlobalModel::Scan {
  Cloud::Ptr points;
  Features::Ptr features;
};

void GlobalModel::ScanDeleter::operator()(Scan* scan) const { delete scan; }

int GlobalModel::ScanSize(const Scan& scan) { return static_cast<int>(scan.points->size()); }

std::vector<Eigen::Vector3d> GlobalModel::ScanPoints(const Scan& scan) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(scan.points->size());
  for (const pcl::PointXYZ& p : *scan.points) points.emplace_back(p.x, p.y, p.z);
  return points;
}

GlobalModel::GlobalModel(const SurfaceSamples& dense, const GlobalSettings& settings)
    : impl_(new Impl), settings_(settings) {
  // One sample per voxel (the first), keeping its exact face normal.
  struct KeyHash {
    size_t operator()(const Eigen::Vector3i& k) const {
      return (size_t(k.x()) * 73856093u) ^ (size_t(k.y()) * 19349663u) ^ (size_t(k.z()) * 83492791u);
    }
  };
  struct KeyEqual {
    bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
  };
  std::unordered_map<Eigen::Vector3i, size_t, KeyHash, KeyEqual> voxels;
  Cloud::Ptr cloud(new Cloud);
  Normals::Ptr normals(new Normals);
  for (size_t i = 0; i < dense.points_w.size(); ++i) {
    const Eigen::Vector3i key = (dense.points_w[i] / settings.voxel_m).array().floor().cast<int>();
    if (!voxels.emplace(key, i).second) continue;
    const Eigen::Vector3f p = dense.points_w[i].cast<float>();
    const Eigen::Vector3f n = dense.normals_w[i].cast<float>();
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    normals->push_back(pcl::Normal(n.x(), n.y(), n.z()));
  }
  Features::Ptr features = Describe(cloud, normals, settings.feature_radius_m);
  KeepFinite(&cloud, &normals, &features);
  impl_->points = cloud;
  impl_->features = features;
}

GlobalModel::~GlobalModel() = default;

int GlobalModel::size() const { return static_cast<int>(impl_->points->size()); }

GlobalModel::ScanPtr GlobalModel::PrepareScan(const std::vector<Eigen::Vector3d>& points_s,
                                               std::string* notes, double* voxel_seconds,
                                               double* table_seconds,
                                               double* feature_seconds) const {
  auto start = std::chrono::steady_clock::now();
  // An even subset of at most kMaxVoxelInput points feeds the voxel grid
  // (a dense scan has tens of points per voxel; every k-th keeps them).
  constexpr size_t kMaxVoxelInput = 1000000;
  const size_t stride = std::max<size_t>(1, (points_s.size() + kMaxVoxelInput - 1) / kMaxVoxelInput);
  Cloud::Ptr full(new Cloud);
  full->reserve(points_s.size() / stride + 1);
  for (size_t i = 0; i < points_s.size(); i += stride) {
    const Eigen::Vector3d& p = points_s[i];
    full->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  }
  Cloud::Ptr voxels(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(full);
  grid.setLeafSize(float(settings_.voxel_m), float(settings_.voxel_m), float(settings_.voxel_m));
  grid.setMinimumPointsNumberPerVoxel(static_cast<unsigned>(settings_.min_points_per_voxel));
  grid.filter(*voxels);
  full.reset();
  *voxel_seconds = SecondsSince(start);

  start = std::chrono::steady_clock::now();
  pcl::SACSegmentation<pcl::PointXYZ> plane;
  plane.setModelType(pcl::SACMODEL_PLANE);
  plane.setMethodType(pcl::SAC_RANSAC);
  plane.setDistanceThreshold(settings_.table_distance_m);
  plane.setMaxIterations(500);
  plane.setOptimizeCoefficients(true);
  plane.setInputCloud(voxels);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  if (voxels->size() >= 3) plane.segment(inliers, coefficients);
  const double plane_area = double(inliers.indices.size()) * settings_.voxel_m * settings_.voxel_m;
  Cloud::Ptr remaining(new Cloud);
  if (plane_area > settings_.table_min_area_m2) {
    std::vector<char> on_plane(voxels->size(), 0);
    for (const int i : inliers.indices) on_plane[i] = 1;
    for (size_t i = 0; i < voxels->size(); ++i) {
      if (!on_plane[i]) remaining->push_back((*voxels)[i]);
    }
    std::ostringstream note;
    note.precision(3);
    note << "dominant plane removed (" << plane_area << " m^2, " << inliers.indices.size()
         << " of " << voxels->size() << " voxels)";
    *notes = note.str();
  } else {
    remaining = voxels;
  }
  *table_seconds = SecondsSince(start);

  start = std::chrono::steady_clock::now();
  ScanPtr scan(new Scan);
  Normals::Ptr normals(new Normals);
  if (remaining->size() >= 3) {
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimate;
    estimate.setInputCloud(remaining);
    estimate.setRadiusSearch(settings_.normal_radius_m);
    estimate.setViewPoint(0.0f, 0.0f, 0.0f);  // the sensor
    estimate.compute(*normals);
    KeepFinite(&remaining, &normals, nullptr);
  }
  scan->points = remaining;
  scan->features = remaining->empty() ? Features::Ptr(new Features)
                                      : Describe(remaining, normals, settings_.feature_radius_m);
  Cloud::Ptr points = scan->points;
  KeepFinite(&points, &normals, &scan->features);
  scan->points = points;
  *feature_seconds = SecondsSince(start);
  return scan;
}

bool GlobalModel::Align(const Scan& scan, unsigned seed, Rigid3d* T_w_s, double* fitness) const {
  if (scan.points->size() < 3 || impl_->points->size() < 3) return false;
  pcl::SampleConsensusPrerejective<pcl::PointXYZ, pcl::PointXYZ, pcl::FPFHSignature33> align;
  align.setInputSource(scan.points);
  align.setSourceFeatures(scan.features);
  align.setInputTarget(impl_->points);
  align.setTargetFeatures(impl_->features);
  align.setMaximumIterations(settings_.iterations);
  align.setNumberOfSamples(3);
  align.setCorrespondenceRandomness(settings_.correspondence_randomness);
  align.setSimilarityThreshold(float(settings_.similarity_threshold));
  align.setMaxCorrespondenceDistance(2.5 * settings_.voxel_m);
  align.setInlierFraction(float(settings_.inlier_fraction));
  // SampleConsensusPrerejective draws its samples with std::rand().
  std::srand(seed);
  Cloud aligned;
  align.align(aligned);
  if (!align.hasConverged()) return false;
  const Eigen::Matrix4d m = align.getFinalTransformation().cast<double>();
  T_w_s->rotation = m.topLeftCorner<3, 3>();
  T_w_s->translation = m.topRightCorner<3, 1>();
  // Re-orthonormalise the single-precision rotation.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(T_w_s->rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  T_w_s->rotation = svd.matrixU() * svd.matrixV().transpose();
  *fitness = align.getFitnessScore();
  return true;
}

}  // namespace robocal::matching_internal
