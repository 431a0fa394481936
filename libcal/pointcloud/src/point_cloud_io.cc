#include "robocal/point_cloud_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "point_cloud_headers.h"
#include "robocal/file_io.h"

namespace robocal {
namespace {

std::string LowerExtension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string extension = path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// Sets PCL's console verbosity to "always" (nothing but forced output) for
// the lifetime of the object: its readers print errors and warnings to
// stderr, and ours is the one line the caller reports.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

const pcl::PCLPointField* FindField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const pcl::PCLPointField& field : cloud.fields) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

// One coordinate of point `index` as double, from the field's datatype.
double ReadCoordinate(const pcl::PCLPointCloud2& cloud, const pcl::PCLPointField& field,
                      std::size_t index) {
  const std::uint8_t* at = cloud.data.data() + index * cloud.point_step + field.offset;
  switch (field.datatype) {
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, at, 8); return v; }
    case pcl::PCLPointField::INT32: { std::int32_t v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::UINT32: { std::uint32_t v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::INT16: { std::int16_t v; std::memcpy(&v, at, 2); return v; }
    case pcl::PCLPointField::UINT16: { std::uint16_t v; std::memcpy(&v, at, 2); return v; }
    case pcl::PCLPointField::INT8: { std::int8_t v; std::memcpy(&v, at, 1); return v; }
    case pcl::PCLPointField::UINT8: { std::uint8_t v; std::memcpy(&v, at, 1); return v; }
    default: return std::nan("");
  }
}

}  // namespace

StatusOr<std::vector<Eigen::Vector3d>> ReadPointCloud(const std::string& path,
                                                      PointCloudReadInfo* info) {
  const std::string extension = LowerExtension(path);
  if (extension != "ply" && extension != "pcd") {
    return Status::Error(path + ": expected a point-cloud file ending in .ply or .pcd");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) return Status::Error(path + ": cannot open: " + std::strerror(errno));
    probe.seekg(0, std::ios::end);
    if (probe.tellg() <= 0) return Status::Error(path + ": empty file");
  }
  // A directory opens as a stream on Linux; ReadTextFile's check names it.
  StatusOr<std::string> readable = ReadTextFile(path);
  if (!readable.ok()) return readable.status();
  const std::string& bytes = *readable;
  if (extension == "ply" && bytes.compare(0, 3, "ply") != 0) {
    return Status::Error(path + ": not a PLY file (expected the first line \"ply\")");
  }
  if (extension == "ply") ROBOCAL_RETURN_IF_ERROR(pointcloud_internal::CheckPlyHeader(bytes, path));
  if (extension == "pcd") ROBOCAL_RETURN_IF_ERROR(pointcloud_internal::CheckPcdHeader(bytes, path));

  pcl::PCLPointCloud2 cloud;
  int result = -1;
  try {
    QuietPcl quiet;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0;
    if (extension == "ply") {
      pcl::PLYReader reader;
      result = reader.read(path, cloud, origin, orientation, version);
    } else {
      pcl::PCDReader reader;
      result = reader.read(path, cloud, origin, orientation, version);
    }
  } catch (const std::exception& e) {
    return Status::Error(path + ": not a readable " + extension + " point cloud (" + e.what() + ")");
  }
  if (result < 0) {
    return Status::Error(path + ": not a readable " + extension +
                         " point cloud (bad header, unparseable or truncated data)");
  }
  const pcl::PCLPointField* x = FindField(cloud, "x");
  const pcl::PCLPointField* y = FindField(cloud, "y");
  const pcl::PCLPointField* z = FindField(cloud, "z");
  if (x == nullptr || y == nullptr || z == nullptr) {
    return Status::Error(path + ": no x, y, z fields (expected vertex properties x, y, z)");
  }
  const std::size_t count = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.data.size() < count * cloud.point_step) {
    return Status::Error(path + ": truncated (" + std::to_string(count) + " points declared, data for " +
                         std::to_string(cloud.point_step == 0 ? 0 : cloud.data.size() / cloud.point_step) +
                         ")");
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  std::size_t invalid = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d p(ReadCoordinate(cloud, *x, i), ReadCoordinate(cloud, *y, i),
                            ReadCoordinate(cloud, *z, i));
    if (!p.allFinite()) {
      ++invalid;
      continue;
    }
    points.push_back(p);
  }
  if (info != nullptr) {
    info->points_in_file = count;
    info->invalid_dropped = invalid;
  }
  if (points.empty()) {
    return Status::Error(path + ": no valid points (" + std::to_string(count) + " in the file, " +
                         std::to_string(invalid) + " NaN/infinite)");
  }
  return points;
}

Status WritePointCloudPly(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  return WriteFileAtomically(path, [&points](std::string* bytes) {
    const std::string header = "ply\nformat binary_little_endian 1.0\ncomment robocal point cloud, metres\n"
                               "element vertex " + std::to_string(points.size()) +
                               "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
    bytes->reserve(header.size() + points.size() * 24);
    bytes->assign(header);
    // x86-64 and aarch64 are little-endian; memcpy keeps the IEEE bytes.
    static_assert(sizeof(double) == 8, "PLY double is 8 bytes");
    for (const Eigen::Vector3d& p : points) {
      const double xyz[3] = {p.x(), p.y(), p.z()};
      bytes->append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
    }
    return Status::Ok();
  });
}

Eigen::Vector3d BoundingBoxExtent(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return hi - lo;
}

}  // namespace robocal
