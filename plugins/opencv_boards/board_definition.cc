// Parser of the board definitions (the three spellings in board_definition.h).
#include "board_definition.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "robocal/target_model.h"

namespace robocal::opencv_boards {
namespace {

// OpenCV's cv::aruco::PREDEFINED_DICTIONARY_NAME, in its order (0..20).
const char* const kDictionaryNames[] = {
    "DICT_4X4_50",   "DICT_4X4_100",   "DICT_4X4_250",   "DICT_4X4_1000",       "DICT_5X5_50",
    "DICT_5X5_100",  "DICT_5X5_250",   "DICT_5X5_1000",  "DICT_6X6_50",         "DICT_6X6_100",
    "DICT_6X6_250",  "DICT_6X6_1000",  "DICT_7X7_50",    "DICT_7X7_100",        "DICT_7X7_250",
    "DICT_7X7_1000", "DICT_ARUCO_ORIGINAL", "DICT_APRILTAG_16h5", "DICT_APRILTAG_25h9",
    "DICT_APRILTAG_36h10", "DICT_APRILTAG_36h11"};
constexpr int kNumDictionaries = 21;
// Markers in each dictionary (ids 0..n-1).
const int kDictionarySizes[kNumDictionaries] = {50,  100, 250, 1000, 50,   100, 250, 1000, 50,  100, 250,
                                                1000, 50, 100, 250,  1000, 1024, 30, 35,   2320, 587};

// The keys of one definition, flattened (a ROS-Industrial target_finder map
// is read in place of the top level), with their line numbers for messages.
class Keys {
 public:
  Keys(const YAML::Node& map, std::string source) : map_(map), source_(std::move(source)) {}

  bool Has(const std::string& key) const { return map_[key].IsDefined() && !map_[key].IsNull(); }
  Status Error(const std::string& key, const std::string& what) const {
    const YAML::Node node = map_[key];
    std::string where = source_ + ": ";
    if (node.IsDefined() && node.Mark().line >= 0) where += "line " + std::to_string(node.Mark().line + 1) + ": ";
    return Status::Error(where + key + ": " + what);
  }
  Status Missing(const std::string& key, const std::string& of) const {
    return Status::Error(source_ + ": " + key + ": missing (required key of " + of + ")");
  }
  std::string Text(const std::string& key) const {
    const YAML::Node node = map_[key];
    return node.IsScalar() ? node.Scalar() : std::string("a ") + (node.IsMap() ? "map" : "list");
  }
  Status Int(const std::string& key, int min, int* value) const {
    double d = 0.0;
    if (!Number(key, &d) || d != std::floor(d) || d < min || d > 1e7) {
      return Error(key, "expected an integer >= " + std::to_string(min) + ", got '" + Text(key) + "'");
    }
    *value = static_cast<int>(d);
    return Status::Ok();
  }
  Status Length(const std::string& key, double* value, bool allow_zero = false) const {
    if (!Number(key, value) || !(*value > 0.0 || (allow_zero && *value == 0.0)) || *value > 100.0) {
      return Error(key, std::string("expected a length ") + (allow_zero ? ">= 0" : "> 0") +
                            " in metres, got '" + Text(key) + "'");
    }
    return Status::Ok();
  }
  Status Bool(const std::string& key, bool* value) const {
    const std::string t = Text(key);
    if (t == "true" || t == "True" || t == "TRUE" || t == "1") *value = true;
    else if (t == "false" || t == "False" || t == "FALSE" || t == "0") *value = false;
    else return Error(key, "expected true or false, got '" + t + "'");
    return Status::Ok();
  }
  // Every key must be one of `known`.
  Status OnlyKnown(const std::vector<std::string>& known) const {
    const std::set<std::string> allowed(known.begin(), known.end());
    for (const auto& item : map_) {
      const std::string key = item.first.IsScalar() ? item.first.Scalar() : "?";
      if (allowed.count(key)) continue;
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      return Error(key, "unknown key (expected one of " + list + ")");
    }
    return Status::Ok();
  }

 private:
  bool Number(const std::string& key, double* value) const {
    const YAML::Node node = map_[key];
    if (!node.IsScalar()) return false;
    const std::string& t = node.Scalar();
    char* end = nullptr;
    *value = std::strtod(t.c_str(), &end);
    return !t.empty() && end == t.c_str() + t.size() && std::isfinite(*value);
  }

  YAML::Node map_;
  std::string source_;
};

const std::vector<std::string> kCommonKeys = {"plugin", "name", "description", "polarity", "margin"};

std::vector<std::string> With(std::vector<std::string> keys) {
  keys.insert(keys.end(), kCommonKeys.begin(), kCommonKeys.end());
  return keys;
}

Status ReadDictionary(const Keys& keys, const std::string& key, int* dictionary) {
  const std::string t = keys.Text(key);
  for (int i = 0; i < kNumDictionaries; ++i) {
    if (t == kDictionaryNames[i] || t == std::to_string(i)) {
      *dictionary = i;
      return Status::Ok();
    }
  }
  return keys.Error(key, "expected an OpenCV ArUco dictionary (a name such as DICT_6X6_250 or its number "
                         "0..20), got '" + t + "'");
}

// Kalibr: target_type checkerboard | circlegrid (| aprilgrid: apriltag_board).
Status ReadKalibr(const Keys& keys, BoardDefinition* def) {
  const std::string type = keys.Text("target_type");
  if (type == "aprilgrid") {
    return keys.Error("target_type", "'aprilgrid' is read by the apriltag_board plugin "
                                     "(\"plugin\": \"apriltag_board\"; docs/targets-apriltag.md)");
  }
  if (type == "checkerboard") {
    ROBOCAL_RETURN_IF_ERROR(keys.OnlyKnown(With({"target_type", "targetCols", "targetRows", "rowSpacingMeters",
                                                 "colSpacingMeters"})));
    def->type = BoardType::kChessboard;
    const std::string of = "a Kalibr checkerboard";
    for (const char* k : {"targetCols", "targetRows", "rowSpacingMeters", "colSpacingMeters"}) {
      if (!keys.Has(k)) return keys.Missing(k, of);
    }
    ROBOCAL_RETURN_IF_ERROR(keys.Int("targetCols", 3, &def->cols));
    ROBOCAL_RETURN_IF_ERROR(keys.Int("targetRows", 3, &def->rows));
    ROBOCAL_RETURN_IF_ERROR(keys.Length("colSpacingMeters", &def->pitch_x));
    ROBOCAL_RETURN_IF_ERROR(keys.Length("rowSpacingMeters", &def->pitch_y));
    return Status::Ok();
  }
  if (type == "circlegrid") {
    ROBOCAL_RETURN_IF_ERROR(keys.OnlyKnown(With({"target_type", "targetCols", "targetRows", "spacingMeters",
                                                 "asymmetricGrid", "circleDiameterMeters"})));
    const std::string of = "a Kalibr circlegrid";
    for (const char* k : {"targetCols", "targetRows", "spacingMeters"}) {
      if (!keys.Has(k)) return keys.Missing(k, of);
    }
    if (!keys.Has("circleDiameterMeters")) {
      return keys.Missing("circleDiameterMeters",
                          of + " for robocal: Kalibr's file has no circle size, the circle-centre bias "
                               "correction (paper Section 5.6) needs it");
    }
    bool asymmetric = false;
    if (keys.Has("asymmetricGrid")) ROBOCAL_RETURN_IF_ERROR(keys.Bool("asymmetricGrid", &asymmetric));
    def->type = asymmetric ? BoardType::kAsymmetricCircles : BoardType::kSymmetricCircles;
    ROBOCAL_RETURN_IF_ERROR(keys.Int("targetCols", 3, &def->cols));
    ROBOCAL_RETURN_IF_ERROR(keys.Int("targetRows", 3, &def->rows));
    ROBOCAL_RETURN_IF_ERROR(keys.Length("spacingMeters", &def->pitch_x));
    ROBOCAL_RETURN_IF_ERROR(keys.Length("circleDiameterMeters", &def->circle_diameter));
    def->pitch_y = def->pitch_x;
    return Status::Ok();
  }
  return keys.Error("target_type", "expected 'checkerboard' or 'circlegrid' (Kalibr; 'aprilgrid' is read by "
                                   "apriltag_board), got '" + type + "'");
}

// ROS-Industrial industrial_calibration: target_finder of cal_data.yaml.
Status ReadRosIndustrial(const Keys& keys, BoardDefinition* def) {
  const std::string type = keys.Text("type");
  if (type == "ModifiedCircleGridTargetFinder") {
    return keys.Error("type", "the modified circle grid (origin dot) is read by the halcon_circles plugin, "
                              "layout rect_grid_origin_dot (docs/targets.md; `robocal import "
                              "industrial-calibration` writes its definition)");
  }
  if (type != "CharucoGridTargetFinder") {
    return keys.Error("type", "expected CharucoGridTargetFinder, got '" + type + "'");
  }
  ROBOCAL_RETURN_IF_ERROR(
      keys.OnlyKnown(With({"type", "rows", "cols", "chessboard_dim", "aruco_marker_dim", "dictionary"})));
  const std::string of = "a ROS-Industrial CharucoGridTargetFinder";
  for (const char* k : {"rows", "cols", "chessboard_dim", "aruco_marker_dim", "dictionary"}) {
    if (!keys.Has(k)) return keys.Missing(k, of);
  }
  def->type = BoardType::kCharuco;
  ROBOCAL_RETURN_IF_ERROR(keys.Int("cols", 3, &def->cols));
  ROBOCAL_RETURN_IF_ERROR(keys.Int("rows", 3, &def->rows));
  ROBOCAL_RETURN_IF_ERROR(keys.Length("chessboard_dim", &def->pitch_x));
  ROBOCAL_RETURN_IF_ERROR(keys.Length("aruco_marker_dim", &def->marker_size));
  ROBOCAL_RETURN_IF_ERROR(ReadDictionary(keys, "dictionary", &def->dictionary));
  def->pitch_y = def->pitch_x;
  return Status::Ok();
}

// OpenCV's calibration sample: pattern, board_width, board_height, ...
Status ReadOpenCv(const Keys& keys, BoardDefinition* def) {
  const std::string pattern = keys.Text("pattern");
  const std::map<std::string, BoardType> types = {{"chessboard", BoardType::kChessboard},
                                                  {"charuco", BoardType::kCharuco},
                                                  {"circles", BoardType::kSymmetricCircles},
                                                  {"acircles", BoardType::kAsymmetricCircles}};
  const auto it = types.find(pattern);
  if (it == types.end()) {
    return keys.Error("pattern", "expected chessboard, charuco, circles or acircles, got '" + pattern + "'");
  }
  def->type = it->second;
  std::vector<std::string> required = {"board_width", "board_height", "square_size"};
  if (def->type == BoardType::kCharuco) required.insert(required.end(), {"marker_size", "dictionary"});
  if (def->IsCircleGrid()) required.push_back("circle_diameter");
  std::vector<std::string> known = required;
  known.push_back("pattern");
  ROBOCAL_RETURN_IF_ERROR(keys.OnlyKnown(With(known)));
  const std::string of = std::string("an OpenCV ") + pattern + " definition";
  for (const std::string& k : required) {
    if (!keys.Has(k)) return keys.Missing(k, of);
  }
  ROBOCAL_RETURN_IF_ERROR(keys.Int("board_width", 3, &def->cols));
  ROBOCAL_RETURN_IF_ERROR(keys.Int("board_height", 3, &def->rows));
  ROBOCAL_RETURN_IF_ERROR(keys.Length("square_size", &def->pitch_x));
  def->pitch_y = def->pitch_x;
  if (def->type == BoardType::kCharuco) {
    ROBOCAL_RETURN_IF_ERROR(keys.Length("marker_size", &def->marker_size));
    ROBOCAL_RETURN_IF_ERROR(ReadDictionary(keys, "dictionary", &def->dictionary));
  }
  if (def->IsCircleGrid()) ROBOCAL_RETURN_IF_ERROR(keys.Length("circle_diameter", &def->circle_diameter));
  return Status::Ok();
}

Status ReadCommon(const Keys& keys, BoardDefinition* def) {
  if (keys.Has("plugin") && keys.Text("plugin") != "opencv_boards") {
    return keys.Error("plugin", "expected 'opencv_boards', got '" + keys.Text("plugin") + "'");
  }
  def->name = keys.Has("name") ? keys.Text("name") : BoardTypeName(def->type);
  if (keys.Has("polarity")) {
    const std::string p = keys.Text("polarity");
    if (!def->IsCircleGrid()) return keys.Error("polarity", "only circle grids have a polarity");
    if (p == "dark") def->polarity = Polarity::kDark;
    else if (p == "light") def->polarity = Polarity::kLight;
    else if (p == "either") def->polarity = Polarity::kEither;
    else return keys.Error("polarity", "expected dark, light or either, got '" + p + "'");
  }
  def->margin = std::max(def->pitch_x, def->pitch_y);
  if (keys.Has("margin")) ROBOCAL_RETURN_IF_ERROR(keys.Length("margin", &def->margin, /*allow_zero=*/true));
  return Status::Ok();
}

// Geometric consistency of a parsed definition.
Status Check(const Keys& keys, const BoardDefinition& def) {
  if (static_cast<long long>(def.cols) * def.rows > kMaxTargetMarks) {
    return Status::Error(keys.Error("rows", "").message() + "expected at most " +
                         std::to_string(kMaxTargetMarks) + " points, got " + std::to_string(def.cols) + " x " +
                         std::to_string(def.rows));
  }
  if (def.type == BoardType::kCharuco) {
    if (def.marker_size >= def.pitch_x) {
      return Status::Error(keys.Error("marker_size", "").message() +
                           "expected a marker smaller than the square (" + std::to_string(def.pitch_x) + " m)");
    }
    const int markers = (def.cols * def.rows) / 2;
    if (markers > kDictionarySizes[def.dictionary]) {
      return Status::Error(keys.Error("dictionary", "").message() + "expected a dictionary with at least " +
                           std::to_string(markers) + " markers for " + std::to_string(def.cols) + " x " +
                           std::to_string(def.rows) + " squares, " + kDictionaryNames[def.dictionary] +
                           " has " + std::to_string(kDictionarySizes[def.dictionary]));
    }
  }
  if (def.IsCircleGrid()) {
    // Nearest neighbours: the pitch (symmetric) or the diagonal neighbour of
    // the staggered rows (asymmetric: pitch * sqrt(2)).
    const double nearest = def.type == BoardType::kSymmetricCircles ? def.pitch_x : def.pitch_x * std::sqrt(2.0);
    if (def.circle_diameter >= nearest) {
      return Status::Error(keys.Error("circle_diameter", "").message() +
                           "expected circles smaller than their distance (" + std::to_string(nearest) +
                           " m), they must not touch");
    }
  }
  return Status::Ok();
}

}  // namespace

const char* BoardTypeName(BoardType type) {
  switch (type) {
    case BoardType::kChessboard: return "chessboard";
    case BoardType::kCharuco: return "charuco";
    case BoardType::kSymmetricCircles: return "circles";
    case BoardType::kAsymmetricCircles: return "acircles";
  }
  return "?";
}

StatusOr<BoardDefinition> ParseBoardDefinition(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML/JSON: " + e.msg);
  }
  if (!root.IsMap()) return Status::Error(source + ": expected a map of definition keys (YAML or JSON object)");
  BoardDefinition def;
  try {
    const Keys top(root, source);
    if (top.Has("target_finder")) {
      if (!root["target_finder"].IsMap()) return top.Error("target_finder", "expected a map");
      const Keys finder(root["target_finder"], source + ": target_finder");
      ROBOCAL_RETURN_IF_ERROR(ReadRosIndustrial(finder, &def));
      ROBOCAL_RETURN_IF_ERROR(ReadCommon(finder, &def));
      ROBOCAL_RETURN_IF_ERROR(Check(finder, def));
      return def;
    }
    if (top.Has("target_type")) {
      ROBOCAL_RETURN_IF_ERROR(ReadKalibr(top, &def));
    } else if (top.Has("pattern")) {
      ROBOCAL_RETURN_IF_ERROR(ReadOpenCv(top, &def));
    } else {
      return Status::Error(source + ": expected target_type (Kalibr), pattern (OpenCV) or target_finder "
                                    "(ROS-Industrial) (docs/targets-opencv.md)");
    }
    ROBOCAL_RETURN_IF_ERROR(ReadCommon(top, &def));
    ROBOCAL_RETURN_IF_ERROR(Check(top, def));
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return def;
}

}  // namespace robocal::opencv_boards
