// A small validator for the subset of JSON Schema 2020-12 that the schemas
// in docs/ use (docs/dataset.schema.json, docs/report.schema.json), shared by
// the schema tests. An unknown keyword fails the test, so a schema cannot
// outgrow the validator.
#pragma once

#include <cmath>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace robocal::test_support {

using nlohmann::json;

// A validator for the keywords docs/dataset.schema.json and
// docs/report.schema.json use. An unknown
// keyword fails the test, so the schema cannot outgrow the validator.
class SchemaSubsetValidator {
 public:
  explicit SchemaSubsetValidator(const json& root) : root_(root) {}

  // Returns "" when `value` is valid, else the path of the first violation.
  std::string Check(const json& value, const json& schema, const std::string& path) const {
    for (const auto& [keyword, argument] : schema.items()) {
      if (!kKnown.count(keyword)) {
        ADD_FAILURE() << "schema keyword \"" << keyword << "\" not supported by the test";
      }
    }
    if (schema.contains("$ref")) {
      const std::string ref = schema["$ref"];
      EXPECT_EQ(ref.rfind("#/$defs/", 0), 0u) << ref;
      const std::string error = Check(value, root_.at("$defs").at(ref.substr(8)), path);
      if (!error.empty()) return error;
    }
    if (schema.contains("type") && !HasType(value, schema["type"])) return path + ": type";
    if (schema.contains("const") && value != schema["const"]) return path + ": const";
    if (value.is_string()) {
      const std::string text = value;
      if (schema.contains("minLength") && text.size() < schema["minLength"].get<size_t>()) {
        return path + ": minLength";
      }
      if (schema.contains("pattern") &&
          !std::regex_search(text, std::regex(schema["pattern"].get<std::string>()))) {
        return path + ": pattern";
      }
    }
    if (value.is_number()) {
      const double x = value;
      if (schema.contains("minimum") && x < schema["minimum"].get<double>()) return path + ": minimum";
      if (schema.contains("exclusiveMinimum") && x <= schema["exclusiveMinimum"].get<double>()) {
        return path + ": exclusiveMinimum";
      }
    }
    if (value.is_array()) {
      if (schema.contains("minItems") && value.size() < schema["minItems"].get<size_t>()) {
        return path + ": minItems";
      }
      if (schema.contains("maxItems") && value.size() > schema["maxItems"].get<size_t>()) {
        return path + ": maxItems";
      }
      const size_t prefix = schema.contains("prefixItems") ? schema["prefixItems"].size() : 0;
      for (size_t i = 0; i < value.size(); ++i) {
        const std::string at = path + "[" + std::to_string(i) + "]";
        std::string error;
        if (i < prefix) error = Check(value[i], schema["prefixItems"][i], at);
        else if (schema.contains("items")) error = Check(value[i], schema["items"], at);
        if (!error.empty()) return error;
      }
    }
    if (value.is_object()) {
      for (const json& key : schema.value("required", json::array())) {
        if (!value.contains(key.get<std::string>())) return path + "." + key.get<std::string>() + ": required";
      }
      const json dependent = schema.value("dependentRequired", json::object());
      for (const auto& [key, needed] : dependent.items()) {
        if (!value.contains(key)) continue;
        for (const json& other : needed) {
          if (!value.contains(other.get<std::string>())) return path + "." + key + ": dependentRequired";
        }
      }
      const json properties = schema.value("properties", json::object());
      for (const auto& [key, member] : value.items()) {
        const std::string at = path.empty() ? key : path + "." + key;
        std::string error;
        if (properties.contains(key)) {
          error = Check(member, properties[key], at);
        } else if (schema.contains("additionalProperties")) {
          const json& extra = schema["additionalProperties"];
          if (extra.is_boolean()) error = extra.get<bool>() ? "" : at + ": additionalProperties";
          else error = Check(member, extra, at);
        }
        if (!error.empty()) return error;
      }
    }
    for (const json& sub : schema.value("allOf", json::array())) {
      const std::string error = Check(value, sub, path);
      if (!error.empty()) return error;
    }
    if (schema.contains("anyOf") && Matching(value, schema["anyOf"], path) == 0) return path + ": anyOf";
    if (schema.contains("oneOf") && Matching(value, schema["oneOf"], path) != 1) return path + ": oneOf";
    return "";
  }

 private:
  int Matching(const json& value, const json& alternatives, const std::string& path) const {
    int count = 0;
    for (const json& sub : alternatives) count += Check(value, sub, path).empty() ? 1 : 0;
    return count;
  }

  static bool HasType(const json& value, const std::string& type) {
    if (type == "object") return value.is_object();
    if (type == "array") return value.is_array();
    if (type == "string") return value.is_string();
    if (type == "number") return value.is_number();
    if (type == "boolean") return value.is_boolean();
    if (type == "null") return value.is_null();
    if (type == "integer") {
      return value.is_number_integer() ||
             (value.is_number_float() && value.get<double>() == std::floor(value.get<double>()));
    }
    ADD_FAILURE() << "type \"" << type << "\" not supported by the test";
    return false;
  }

  const std::set<std::string> kKnown = {
      "$schema", "$id", "$defs", "$ref", "title", "description", "type", "const", "minLength",
      "pattern", "minimum", "exclusiveMinimum", "minItems", "maxItems", "items", "prefixItems",
      "required", "dependentRequired", "properties", "additionalProperties", "allOf", "anyOf",
      "oneOf"};
  const json& root_;
};

}  // namespace robocal::test_support
