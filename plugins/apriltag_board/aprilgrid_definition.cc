// Parser of the AprilGrid definition (format in aprilgrid_definition.h).
#include "aprilgrid_definition.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "robocal/target_model.h"

#include "json_node.h"

namespace robocal::apriltag_board {
namespace {

const char* const kKnownKeys[] = {"target_type", "tagCols",    "tagRows",     "tagSize",
                                  "tagSpacing",  "codeOffset", "plateMargin", "quadDecimate",
                                  "plugin",      "name",       "description"};
constexpr int kTag36h11Codes = 587;

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

std::string Unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '\'' || s.front() == '"') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

// Raw `key -> value text` from the flat YAML subset.
Status ReadFlatYaml(const std::string& text, const std::string& source,
                    std::map<std::string, std::string>* values) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    // Strip a comment: '#' outside quotes.
    char quote = 0;
    for (size_t i = 0; i < line.size(); ++i) {
      const char ch = line[i];
      if (quote) {
        if (ch == quote) quote = 0;
      } else if (ch == '\'' || ch == '"') {
        quote = ch;
      } else if (ch == '#') {
        line.resize(i);
        break;
      }
    }
    const std::string content = Trim(line);
    if (content.empty() || content == "---" || content == "...") continue;
    const auto colon = content.find(':');
    if (colon == std::string::npos || line.find_first_not_of(" \t") != 0) {
      return Status::Error(source + ": line " + std::to_string(number) +
                           ": expected a flat 'key: value' line, got '" + content + "'");
    }
    const std::string key = Unquote(Trim(content.substr(0, colon)));
    const std::string value = Unquote(Trim(content.substr(colon + 1)));
    if (values->count(key))
      return Status::Error(source + ": line " + std::to_string(number) + ": " + key +
                           ": key given twice");
    (*values)[key] = value;
  }
  return Status::Ok();
}

Status ReadJson(const internal::JsonNode& json, std::map<std::string, std::string>* values) {
  if (!json.IsObject()) return Status::Error(json.File() + ": expected a JSON object");
  for (const auto& [key, value] : json.Value().items()) {
    if (value.is_string()) {
      (*values)[key] = value.get<std::string>();
    } else if (value.is_number()) {
      (*values)[key] = value.dump();
    } else {
      return json.Field(key).Expected("a number or a string");
    }
  }
  return Status::Ok();
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(*value);
}

bool ParseInt(const std::string& text, int* value) {
  double d = 0.0;
  if (!ParseDouble(text, &d) || d != std::floor(d) || std::abs(d) > 1e9) return false;
  *value = static_cast<int>(d);
  return true;
}

StatusOr<AprilGridDefinition> Validate(const std::map<std::string, std::string>& values,
                                       const std::string& source) {
  std::string known;
  for (const char* k : kKnownKeys) known += std::string(known.empty() ? "" : ", ") + k;
  for (const auto& [key, value] : values) {
    bool is_known = false;
    for (const char* k : kKnownKeys) is_known = is_known || key == k;
    if (!is_known)
      return Status::Error(source + ": " + key + ": unknown key (expected " + known + ")");
  }
  auto missing = [&](const char* key) {
    return Status::Error(source + ": " + key + ": missing (required key of an aprilgrid)");
  };
  auto it = values.find("plugin");
  if (it != values.end() && it->second != "apriltag_board")
    return Status::Error(source + ": plugin: expected 'apriltag_board', got '" + it->second + "'");
  it = values.find("target_type");
  if (it == values.end()) return missing("target_type");
  if (it->second != "aprilgrid")
    return Status::Error(source + ": target_type: expected 'aprilgrid', got '" + it->second + "'");

  AprilGridDefinition def;
  struct IntKey { const char* key; int* value; int min; };
  for (const IntKey& k : {IntKey{"tagCols", &def.tag_cols, 1}, IntKey{"tagRows", &def.tag_rows, 1}}) {
    it = values.find(k.key);
    if (it == values.end()) return missing(k.key);
    if (!ParseInt(it->second, k.value) || *k.value < k.min)
      return Status::Error(source + ": " + k.key + ": expected an integer >= 1, got '" +
                           it->second + "'");
  }
  if (4LL * def.tag_cols * def.tag_rows > kMaxTargetMarks) {
    return Status::Error(source + ": tagCols x tagRows: expected at most " +
                         std::to_string(kMaxTargetMarks) + " tag corners (4 per tag), got " +
                         std::to_string(def.tag_cols) + " x " + std::to_string(def.tag_rows) +
                         " tags");
  }
  it = values.find("tagSize");
  if (it == values.end()) return missing("tagSize");
  if (!ParseDouble(it->second, &def.tag_size) || def.tag_size <= 0.0)
    return Status::Error(source + ": tagSize: expected a number > 0 (metres), got '" + it->second + "'");
  it = values.find("tagSpacing");
  if (it == values.end()) return missing("tagSpacing");
  if (!ParseDouble(it->second, &def.tag_spacing) || def.tag_spacing <= 0.0 || def.tag_spacing > 10.0)
    return Status::Error(source + ": tagSpacing: expected a ratio in (0, 10] (gap / tagSize), got '" +
                         it->second + "'");
  it = values.find("codeOffset");
  if (it != values.end() && (!ParseInt(it->second, &def.code_offset) || def.code_offset < 0))
    return Status::Error(source + ": codeOffset: expected an integer >= 0, got '" + it->second + "'");
  if (def.code_offset + def.NumTags() > kTag36h11Codes) {
    std::ostringstream m;
    m << source << ": tagCols, tagRows: " << def.NumTags() << " tags from codeOffset "
      << def.code_offset << " exceed the " << kTag36h11Codes << " codes of tag36h11";
    return Status::Error(m.str());
  }
  it = values.find("plateMargin");
  if (it != values.end()) {
    if (!ParseDouble(it->second, &def.plate_margin) || def.plate_margin < 0.0)
      return Status::Error(source + ": plateMargin: expected a number >= 0 (metres), got '" +
                           it->second + "'");
  } else {
    def.plate_margin = 0.5 * def.tag_size;
  }
  it = values.find("quadDecimate");
  if (it != values.end() &&
      (!ParseDouble(it->second, &def.quad_decimate) || def.quad_decimate < 1.0 || def.quad_decimate > 8.0))
    return Status::Error(source + ": quadDecimate: expected a number in [1, 8], got '" + it->second + "'");
  return def;
}

}  // namespace

StatusOr<AprilGridDefinition> ParseAprilGridDefinition(const std::string& text,
                                                       const std::string& source,
                                                       const std::string& base_dir) {
  std::map<std::string, std::string> values;
  const std::string trimmed = Trim(text);
  if (!trimmed.empty() && trimmed.front() == '{') {
    StatusOr<nlohmann::json> document = internal::ParseJson(trimmed, source);
    ROBOCAL_RETURN_IF_ERROR(document.status());
    const internal::JsonNode json = internal::JsonNode::Root(*document, source);
    if (json.Has("definition_file")) {
      std::string name;
      if (!json.Field("definition_file").ReadText(&name).ok()) {
        return json.Field("definition_file").Expected("a file name (string)");
      }
      const std::string path =
          (name.empty() || name.front() == '/' || base_dir.empty()) ? name : base_dir + "/" + name;
      std::ifstream file(path);
      if (!file) return Status::Error(path + ": cannot open (definition_file of " + source + ")");
      std::ostringstream content;
      content << file.rdbuf();
      return ParseAprilGridDefinition(content.str(), path, base_dir);
    }
    ROBOCAL_RETURN_IF_ERROR(ReadJson(json, &values));
  } else {
    ROBOCAL_RETURN_IF_ERROR(ReadFlatYaml(text, source, &values));
  }
  return Validate(values, source);
}

}  // namespace robocal::apriltag_board
