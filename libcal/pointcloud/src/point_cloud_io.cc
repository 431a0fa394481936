#include "robocal/point_cloud_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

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

// PCL's PCDReader trusts its header (it crashes on some garbage), so the
// header is checked here first: the known keywords in order up to DATA, a
// type and size per field, positive counts, and for binary data enough
// bytes after the header.
Status CheckPcdHeader(const std::string& bytes, const std::string& path) {
  std::istringstream lines(bytes);
  std::string line;
  size_t fields = 0, sizes = 0, types = 0, counts = 0;
  long long width = -1, height = -1, points = -1, point_step = 0;
  std::vector<long long> size_values, count_values;
  std::vector<std::string> type_values;
  std::set<std::string> seen;
  int line_number = 0;
  size_t offset = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    offset += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // PCL's reader misparses a blank or indented header line (the fuzzer's
    // lone "\r" line before VERSION made it dereference null): every line
    // up to DATA starts with a keyword or a '#'.
    if (line.empty() || std::isspace(static_cast<unsigned char>(line[0])) != 0) {
      return Status::Error(path + ": PCD header line " + std::to_string(line_number) +
                           ": expected a keyword or a '#' comment at the start of the line "
                           "(blank and indented lines are not PCD)");
    }
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || keyword[0] == '#') continue;
    const std::string where = path + ": PCD header line " + std::to_string(line_number) + ": ";
    std::vector<std::string> values;
    for (std::string value; words >> value;) values.push_back(value);
    const auto number = [&](const std::string& text, long long* out) {
      char* end = nullptr;
      *out = std::strtoll(text.c_str(), &end, 10);
      return !text.empty() && *end == '\0';
    };
    // PCL's reader misreads a header with a keyword given twice or a field
    // list left empty (the fuzzer's 157 bare "SIZE" lines made it
    // dereference null).
    static const std::set<std::string> kKeywords = {"VERSION", "FIELDS", "SIZE", "TYPE",  "COUNT",
                                                    "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    if (kKeywords.count(keyword) != 0 && !seen.insert(keyword).second) {
      return Status::Error(where + keyword + " given twice");
    }
    if ((keyword == "FIELDS" || keyword == "SIZE" || keyword == "TYPE" || keyword == "COUNT") &&
        values.empty()) {
      return Status::Error(where + "expected one entry per field after " + keyword);
    }
    if (keyword == "VERSION" || keyword == "VIEWPOINT") continue;
    if (keyword == "FIELDS") { fields = values.size(); continue; }
    if (keyword == "TYPE") {
      for (const std::string& t : values) {
        if (t != "F" && t != "I" && t != "U") return Status::Error(where + "expected TYPE F, I or U");
      }
      type_values = values;
      types = values.size();
      continue;
    }
    if (keyword == "SIZE" || keyword == "COUNT") {
      std::vector<long long>& out = keyword == "SIZE" ? size_values : count_values;
      for (const std::string& v : values) {
        long long n = 0;
        if (!number(v, &n) || n < 1 || n > 1000000) {
          return Status::Error(where + "expected positive integers after " + keyword);
        }
        out.push_back(n);
      }
      (keyword == "SIZE" ? sizes : counts) = values.size();
      continue;
    }
    if (keyword == "WIDTH" || keyword == "HEIGHT" || keyword == "POINTS") {
      long long n = 0;
      if (values.size() != 1 || !number(values[0], &n) || n < 0 || n > 2000000000LL) {
        return Status::Error(where + "expected one non-negative integer after " + keyword);
      }
      (keyword == "WIDTH" ? width : keyword == "HEIGHT" ? height : points) = n;
      continue;
    }
    if (keyword == "DATA") {
      if (values.size() != 1 ||
          (values[0] != "ascii" && values[0] != "binary" && values[0] != "binary_compressed")) {
        return Status::Error(where + "expected DATA ascii, binary or binary_compressed");
      }
      if (fields == 0 || sizes != fields || types != fields || (counts != 0 && counts != fields)) {
        return Status::Error(path + ": PCD header: expected FIELDS, SIZE, TYPE (and COUNT) with "
                                    "one entry per field");
      }
      // The sizes PCL has a type for (it reads any other size as garbage:
      // the fuzzer's "SIZE 3 / TYPE F" made it allocate 100 TB).
      for (size_t k = 0; k < fields; ++k) {
        const long long size = size_values[k];
        const bool valid = type_values[k] == "F" ? (size == 4 || size == 8)
                                                 : (size == 1 || size == 2 || size == 4 || size == 8);
        if (!valid) {
          return Status::Error(path + ": PCD header: field " + std::to_string(k + 1) + " has TYPE " +
                               type_values[k] + " and SIZE " + std::to_string(size) + "; expected " +
                               (type_values[k] == "F" ? "SIZE 4 or 8" : "SIZE 1, 2, 4 or 8"));
        }
      }
      if (width < 0) return Status::Error(path + ": PCD header: no WIDTH");
      if (height < 0) height = 1;
      if (points >= 0 && points != width * height) {
        return Status::Error(path + ": PCD header: POINTS is not WIDTH x HEIGHT");
      }
      for (size_t k = 0; k < fields; ++k) {
        point_step += size_values[k] * (counts == 0 ? 1 : count_values[k]);
      }
      const long long data = static_cast<long long>(bytes.size()) - static_cast<long long>(offset);
      if (values[0] == "binary" && data < width * height * point_step) {
        return Status::Error(path + ": truncated (" + std::to_string(width * height) +
                             " points declared, data for " +
                             std::to_string(point_step > 0 ? data / point_step : 0) + ")");
      }
      if (values[0] == "binary_compressed") {
        std::uint32_t compressed = 0;
        if (data < 8) return Status::Error(path + ": truncated (no compressed data)");
        std::memcpy(&compressed, bytes.data() + offset, 4);
        if (static_cast<long long>(compressed) > data - 8) {
          return Status::Error(path + ": truncated (compressed data shorter than declared)");
        }
      }
      return Status::Ok();
    }
    return Status::Error(where + "expected a PCD header keyword (VERSION, FIELDS, SIZE, TYPE, "
                                 "COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA), got \"" +
                         keyword.substr(0, 40) + "\"");
  }
  return Status::Error(path + ": not a PCD file (no DATA line)");
}

// PCL's PLYReader allocates an element's rows as soon as the header ends,
// from the count the header gives (the fuzzer's "element vertex
// 4999999999999999" in a 205-byte file asked for 7.5 GB). So the counts are
// checked against the bytes after end_header first: a row takes at least
// its scalar sizes (plus one list count each) in a binary file, and at least
// two characters per property ("0 ") in an ASCII one.
Status CheckPlyHeader(const std::string& bytes, const std::string& path) {
  static const std::map<std::string, int> kScalarSize = {
      {"char", 1},   {"uchar", 1},  {"int8", 1},   {"uint8", 1},  {"short", 2},   {"ushort", 2},
      {"int16", 2},  {"uint16", 2}, {"int", 4},    {"uint", 4},   {"int32", 4},   {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  std::istringstream lines(bytes);
  std::string line;
  bool ascii = false;
  size_t offset = 0;
  int line_number = 0;
  // Per element: declared rows and the fewest bytes a row can take.
  std::vector<std::pair<long double, long long>> elements;
  while (std::getline(lines, line)) {
    ++line_number;
    offset += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword)) continue;
    const std::string where = path + ": PLY header line " + std::to_string(line_number) + ": ";
    if (keyword == "format") {
      std::string format;
      words >> format;
      ascii = format == "ascii";
    } else if (keyword == "element") {
      std::string name, count_text;
      words >> name >> count_text;
      char* end = nullptr;
      const long double count = std::strtold(count_text.c_str(), &end);
      if (count_text.empty() || *end != '\0' || !(count >= 0) ||
          count_text.find_first_not_of("0123456789") != std::string::npos) {
        return Status::Error(where + "expected \"element NAME COUNT\" with a whole COUNT >= 0");
      }
      elements.push_back({count, 0});
    } else if (keyword == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      long long row_bytes = 2;  // ASCII: one digit and a separator
      if (!ascii) {
        const auto scalar = kScalarSize.find(type);
        row_bytes = scalar != kScalarSize.end() ? scalar->second : 1;  // "list": its count, at least 1
      }
      elements.back().second += row_bytes;
    } else if (keyword == "end_header") {
      // A row without properties takes no bytes, so the bound below says
      // nothing about it, and PCL loops over every declared row (the
      // fuzzer's 4999999999999999 rows of such an element hung it).
      for (const auto& [count, row_bytes] : elements) {
        if (count > 0 && row_bytes == 0) {
          return Status::Error(path + ": PLY header: an element declares rows but no property");
        }
      }
      const long double data = static_cast<long double>(bytes.size()) - static_cast<long double>(offset);
      long double needed = 0;
      for (const auto& [count, row_bytes] : elements) needed += count * static_cast<long double>(row_bytes);
      if (needed > data) {
        const long double rows = elements.empty() ? 0 : elements.front().first;
        char text[160];
        std::snprintf(text, sizeof(text),
                      ": truncated (the header declares %.0Lf rows of its first element; the %.0Lf bytes "
                      "after end_header cannot hold them)",
                      rows, data < 0 ? 0.0L : data);
        return Status::Error(path + text);
      }
      return Status::Ok();
    }
  }
  return Status::Error(path + ": not a PLY file (no end_header line)");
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
  if (extension == "ply") ROBOCAL_RETURN_IF_ERROR(CheckPlyHeader(bytes, path));
  if (extension == "pcd") ROBOCAL_RETURN_IF_ERROR(CheckPcdHeader(bytes, path));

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
