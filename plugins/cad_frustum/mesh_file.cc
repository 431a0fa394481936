#include "mesh_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

namespace robocal {
namespace {

// The most triangles or vertices a mesh file may declare (a CAD model of a
// calibration object has hundreds to a few hundred thousand).
constexpr long long kMaxMeshElements = 10000000;

std::string LowerExtension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string extension = path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::optional<MeshFileContent> Fail(const std::string& message, std::string* error) {
  *error = message;
  return std::nullopt;
}

// Collects triangles, merging vertices with identical coordinates.
class MeshBuilder {
 public:
  int AddVertex(const Eigen::Vector3d& p) {
    const auto key = std::make_tuple(p.x(), p.y(), p.z());
    const auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int index = static_cast<int>(mesh_.vertices.size());
    index_.emplace(key, index);
    mesh_.vertices.push_back(p);
    return index;
  }
  MeshFileContent& Mesh() { return mesh_; }

 private:
  std::map<std::tuple<double, double, double>, int> index_;
  MeshFileContent mesh_;
};

// Shared checks of the result: at least one triangle, finite coordinates,
// three distinct corners of non-zero area.
std::optional<MeshFileContent> Validated(MeshFileContent mesh, const std::string& path,
                                         std::string* error) {
  if (mesh.triangles.empty()) return Fail(path + ": no triangles", error);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite()) {
      return Fail(path + ": vertex " + std::to_string(v) + ": expected finite coordinates", error);
    }
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& k = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(k[0])];
    const double area2 = (mesh.vertices[static_cast<size_t>(k[1])] - a)
                             .cross(mesh.vertices[static_cast<size_t>(k[2])] - a)
                             .norm();
    if (k[0] == k[1] || k[1] == k[2] || k[0] == k[2] || !(area2 > 0.0)) {
      return Fail(path + ": triangle " + std::to_string(t) +
                      ": expected three distinct corners enclosing a non-zero area",
                  error);
    }
  }
  return mesh;
}

// --- STL ----------------------------------------------------------------------

std::optional<MeshFileContent> ReadBinaryStl(const std::string& bytes, const std::string& path,
                                             double scale, std::string* error) {
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  const unsigned long long expected = 84ULL + 50ULL * count;
  if (bytes.size() < expected) {
    return Fail(path + ": truncated binary STL (" + std::to_string(count) + " triangles need " +
                    std::to_string(expected) + " bytes, the file has " +
                    std::to_string(bytes.size()) + ")",
                error);
  }
  MeshBuilder builder;
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = bytes.data() + 84 + 50ULL * t;
    Eigen::Vector3i triangle;
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, record + 12 + 12 * k, 12);
      triangle[k] = builder.AddVertex(scale * Eigen::Vector3d(xyz[0], xyz[1], xyz[2]));
    }
    builder.Mesh().triangles.push_back(triangle);
  }
  return Validated(std::move(builder.Mesh()), path, error);
}

std::optional<MeshFileContent> ReadAsciiStl(const std::string& bytes, const std::string& path,
                                            double scale, std::string* error) {
  std::istringstream lines(bytes);
  std::string line;
  int line_number = 0;
  MeshBuilder builder;
  std::vector<int> corners;
  bool ended = false;
  while (std::getline(lines, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword)) continue;
    const std::string where = path + ": line " + std::to_string(line_number) + ": ";
    if (keyword == "vertex") {
      double x, y, z;
      if (!(words >> x >> y >> z)) return Fail(where + "expected \"vertex x y z\"", error);
      corners.push_back(builder.AddVertex(scale * Eigen::Vector3d(x, y, z)));
    } else if (keyword == "endloop") {
      if (corners.size() != 3) {
        return Fail(where + "expected 3 vertices per facet, got " + std::to_string(corners.size()),
                    error);
      }
      builder.Mesh().triangles.emplace_back(corners[0], corners[1], corners[2]);
      corners.clear();
    } else if (keyword == "endsolid") {
      ended = true;
    } else if (keyword != "solid" && keyword != "facet" && keyword != "outer" &&
               keyword != "endfacet") {
      return Fail(where + "expected an ASCII STL keyword (solid, facet, outer loop, vertex, "
                          "endloop, endfacet, endsolid), got \"" + keyword + "\"",
                  error);
    }
  }
  if (!ended) return Fail(path + ": truncated ASCII STL (no \"endsolid\")", error);
  return Validated(std::move(builder.Mesh()), path, error);
}

// Binary when the size matches the triangle count in the header (some binary
// files also begin with "solid"), else ASCII when it begins with "solid".
std::optional<MeshFileContent> ReadStl(const std::string& bytes, const std::string& path,
                                       double scale, std::string* error) {
  if (bytes.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (bytes.size() == 84ULL + 50ULL * count) return ReadBinaryStl(bytes, path, scale, error);
  }
  if (bytes.compare(0, 5, "solid") == 0) return ReadAsciiStl(bytes, path, scale, error);
  if (bytes.size() >= 84) return ReadBinaryStl(bytes, path, scale, error);
  return Fail(path + ": not an STL file (too short for binary STL and no \"solid\" header)", error);
}

// --- OBJ ----------------------------------------------------------------------

std::optional<MeshFileContent> ReadObj(const std::string& bytes, const std::string& path,
                                       double scale, std::string* error) {
  std::istringstream lines(bytes);
  std::string line;
  int line_number = 0;
  MeshFileContent mesh;
  while (std::getline(lines, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || keyword[0] == '#') continue;
    const std::string where = path + ": line " + std::to_string(line_number) + ": ";
    if (keyword == "v") {
      double x, y, z;
      if (!(words >> x >> y >> z)) return Fail(where + "expected \"v x y z\"", error);
      mesh.vertices.push_back(scale * Eigen::Vector3d(x, y, z));
    } else if (keyword == "f") {
      std::vector<int> corners;
      std::string corner;
      while (words >> corner) {
        // "i", "i/t", "i//n" or "i/t/n"; negative i counts back from the last vertex.
        const std::string index_text = corner.substr(0, corner.find('/'));
        char* end = nullptr;
        const long index = std::strtol(index_text.c_str(), &end, 10);
        const long count = static_cast<long>(mesh.vertices.size());
        const long resolved = index < 0 ? count + index : index - 1;
        if (index_text.empty() || *end != '\0' || index == 0 || resolved < 0 || resolved >= count) {
          return Fail(where + "expected vertex indices in 1.." + std::to_string(count) +
                          " (or -1..-" + std::to_string(count) + "), got \"" + corner + "\"",
                      error);
        }
        corners.push_back(static_cast<int>(resolved));
      }
      if (corners.size() < 3) return Fail(where + "expected a face of at least 3 vertices", error);
      for (size_t k = 1; k + 1 < corners.size(); ++k) {
        mesh.triangles.emplace_back(corners[0], corners[k], corners[k + 1]);
      }
    } else if (keyword != "vn" && keyword != "vt" && keyword != "vp" && keyword != "g" &&
               keyword != "o" && keyword != "s" && keyword != "usemtl" && keyword != "mtllib" &&
               keyword != "l") {
      return Fail(where + "expected an OBJ statement (v, f, vn, vt, g, o, s, usemtl, mtllib), "
                          "got \"" + keyword + "\"",
                  error);
    }
    if (static_cast<long long>(mesh.triangles.size()) > kMaxMeshElements) {
      return Fail(path + ": more than " + std::to_string(kMaxMeshElements) + " triangles", error);
    }
  }
  return Validated(std::move(mesh), path, error);
}

// --- PLY ----------------------------------------------------------------------

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

struct PlyProperty {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // list only
  bool is_list = false;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

int PlyTypeSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
      type == "float32") {
    return 4;
  }
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// Reads binary values from the data part; false at the end of the data.
class PlyBinaryReader {
 public:
  PlyBinaryReader(const std::string& bytes, size_t offset, bool big_endian)
      : bytes_(bytes), offset_(offset), big_endian_(big_endian) {}
  bool Read(const std::string& type, double* value) {
    const int size = PlyTypeSize(type);
    if (offset_ + static_cast<size_t>(size) > bytes_.size()) return false;
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + offset_, static_cast<size_t>(size));
    if (big_endian_) std::reverse(raw, raw + size);
    offset_ += static_cast<size_t>(size);
    if (type == "char" || type == "int8") { std::int8_t v; std::memcpy(&v, raw, 1); *value = v; }
    else if (type == "uchar" || type == "uint8") { *value = raw[0]; }
    else if (type == "short" || type == "int16") { std::int16_t v; std::memcpy(&v, raw, 2); *value = v; }
    else if (type == "ushort" || type == "uint16") { std::uint16_t v; std::memcpy(&v, raw, 2); *value = v; }
    else if (type == "int" || type == "int32") { std::int32_t v; std::memcpy(&v, raw, 4); *value = v; }
    else if (type == "uint" || type == "uint32") { std::uint32_t v; std::memcpy(&v, raw, 4); *value = v; }
    else if (type == "float" || type == "float32") { float v; std::memcpy(&v, raw, 4); *value = v; }
    else { double v; std::memcpy(&v, raw, 8); *value = v; }
    return true;
  }

 private:
  const std::string& bytes_;
  size_t offset_;
  bool big_endian_;
};

// Reads values from the ASCII data part, token by token.
class PlyAsciiReader {
 public:
  PlyAsciiReader(const std::string& bytes, size_t offset) : stream_(bytes.substr(offset)) {}
  bool Read(const std::string&, double* value) { return static_cast<bool>(stream_ >> *value); }

 private:
  std::istringstream stream_;
};

template <typename Reader>
std::optional<MeshFileContent> ReadPlyData(const std::vector<PlyElement>& elements, Reader* reader,
                                           const std::string& path, double scale,
                                           std::string* error) {
  MeshFileContent mesh;
  for (const PlyElement& element : elements) {
    int x = -1, y = -1, z = -1, list = -1;
    for (size_t k = 0; k < element.properties.size(); ++k) {
      const PlyProperty& property = element.properties[k];
      if (property.name == "x") x = static_cast<int>(k);
      if (property.name == "y") y = static_cast<int>(k);
      if (property.name == "z") z = static_cast<int>(k);
      if (property.is_list && (property.name == "vertex_indices" || property.name == "vertex_index")) {
        list = static_cast<int>(k);
      }
    }
    if (element.name == "vertex" && (x < 0 || y < 0 || z < 0)) {
      return Fail(path + ": element vertex: expected properties x, y, z", error);
    }
    if (element.name == "face" && list < 0) {
      return Fail(path + ": element face: expected a list property vertex_indices", error);
    }
    for (long long i = 0; i < element.count; ++i) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& property = element.properties[k];
        const std::string truncated = path + ": truncated or unparseable data in element " +
                                      element.name + " " + std::to_string(i) + " of " +
                                      std::to_string(element.count);
        if (!property.is_list) {
          double value = 0.0;
          if (!reader->Read(property.type, &value)) return Fail(truncated, error);
          if (static_cast<int>(k) == x) p.x() = value;
          if (static_cast<int>(k) == y) p.y() = value;
          if (static_cast<int>(k) == z) p.z() = value;
          continue;
        }
        double count_value = 0.0;
        if (!reader->Read(property.count_type, &count_value)) return Fail(truncated, error);
        if (!(count_value >= 0.0 && count_value <= 1000.0) || count_value != std::floor(count_value)) {
          return Fail(path + ": element " + element.name + " " + std::to_string(i) +
                          ": expected a list length in 0..1000",
                      error);
        }
        std::vector<int> corners;
        for (int c = 0; c < static_cast<int>(count_value); ++c) {
          double index = 0.0;
          if (!reader->Read(property.type, &index)) return Fail(truncated, error);
          // Checked before the cast: a double beyond int's range has no int.
          if (index != std::floor(index) || index < 0.0 ||
              index >= static_cast<double>(mesh.vertices.size())) {
            return Fail(path + ": face " + std::to_string(i) + ": expected vertex indices in 0.." +
                            std::to_string(static_cast<long long>(mesh.vertices.size()) - 1) +
                            " (elements vertex before face)",
                        error);
          }
          corners.push_back(static_cast<int>(index));
        }
        if (static_cast<int>(k) != list) continue;
        if (corners.size() < 3) {
          return Fail(path + ": face " + std::to_string(i) + ": expected at least 3 vertices", error);
        }
        for (size_t c = 1; c + 1 < corners.size(); ++c) {
          mesh.triangles.emplace_back(corners[0], corners[c], corners[c + 1]);
        }
      }
      if (element.name == "vertex") mesh.vertices.push_back(scale * p);
    }
  }
  return Validated(std::move(mesh), path, error);
}

std::optional<MeshFileContent> ReadPly(const std::string& bytes, const std::string& path,
                                       double scale, std::string* error) {
  if (bytes.compare(0, 3, "ply") != 0) {
    return Fail(path + ": not a PLY file (expected the first line \"ply\")", error);
  }
  const size_t end_header = bytes.find("end_header");
  if (end_header == std::string::npos) return Fail(path + ": PLY header without end_header", error);
  const size_t data_start = bytes.find('\n', end_header);
  if (data_start == std::string::npos) return Fail(path + ": truncated PLY (no data)", error);
  std::istringstream header(bytes.substr(0, end_header));
  std::string line;
  std::getline(header, line);  // "ply"
  int line_number = 1;
  std::optional<PlyFormat> format;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || keyword == "comment" || keyword == "obj_info") continue;
    const std::string where = path + ": header line " + std::to_string(line_number) + ": ";
    if (keyword == "format") {
      std::string name, version;
      words >> name >> version;
      if (name == "ascii") format = PlyFormat::kAscii;
      else if (name == "binary_little_endian") format = PlyFormat::kBinaryLittle;
      else if (name == "binary_big_endian") format = PlyFormat::kBinaryBig;
      else return Fail(where + "expected format ascii, binary_little_endian or binary_big_endian", error);
    } else if (keyword == "element") {
      PlyElement element;
      if (!(words >> element.name >> element.count) || element.count < 0 ||
          element.count > kMaxMeshElements) {
        return Fail(where + "expected \"element NAME COUNT\" with COUNT in 0.." +
                        std::to_string(kMaxMeshElements),
                    error);
      }
      elements.push_back(element);
    } else if (keyword == "property") {
      if (elements.empty()) return Fail(where + "property before any element", error);
      PlyProperty property;
      std::string type;
      words >> type;
      if (type == "list") {
        property.is_list = true;
        words >> property.count_type >> property.type;
        if (PlyTypeSize(property.count_type) == 0) {
          return Fail(where + "expected a list count type (uchar, int, ...)", error);
        }
      } else {
        property.type = type;
      }
      if (PlyTypeSize(property.type) == 0 || !(words >> property.name)) {
        return Fail(where + "expected \"property TYPE NAME\" with a PLY scalar type", error);
      }
      elements.back().properties.push_back(property);
    } else {
      return Fail(where + "expected format, element, property or comment, got \"" + keyword + "\"",
                  error);
    }
  }
  if (!format) return Fail(path + ": PLY header without a format line", error);
  if (*format == PlyFormat::kAscii) {
    PlyAsciiReader reader(bytes, data_start + 1);
    return ReadPlyData(elements, &reader, path, scale, error);
  }
  PlyBinaryReader reader(bytes, data_start + 1, *format == PlyFormat::kBinaryBig);
  return ReadPlyData(elements, &reader, path, scale, error);
}

}  // namespace

std::optional<MeshFileContent> ReadMeshFile(const std::string& path, double metres_per_unit,
                                            std::string* error) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Fail(path + ": cannot open: " + std::strerror(errno), error);
  std::ostringstream content;
  content << file.rdbuf();
  const std::string bytes = content.str();
  if (bytes.empty()) return Fail(path + ": empty file", error);
  const std::string extension = LowerExtension(path);
  if (extension == "stl") return ReadStl(bytes, path, metres_per_unit, error);
  if (extension == "obj") return ReadObj(bytes, path, metres_per_unit, error);
  if (extension == "ply") return ReadPly(bytes, path, metres_per_unit, error);
  return Fail(path + ": expected a mesh file ending in .stl, .obj or .ply", error);
}

}  // namespace robocal
