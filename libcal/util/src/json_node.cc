#include "json_node.h"

#include <cmath>
#include <sstream>

#include "robocal/file_io.h"

namespace robocal::internal {

using nlohmann::json;

JsonNode JsonNode::Root(const json& document, const std::string& file) {
  return JsonNode(&document, "", &file);
}

JsonNode JsonNode::At(const json& value, const std::string& path, const std::string& file) {
  return JsonNode(&value, path, &file);
}

const json& JsonNode::Value() const {
  ROBOCAL_CHECK(Exists(), "JsonNode::Value() on the missing field " << Path());
  return *value_;
}

JsonNode JsonNode::Field(const std::string& key) const {
  const std::string path = path_.empty() ? key : path_ + "." + key;
  if (!IsObject()) return JsonNode(nullptr, path, file_);
  const auto it = value_->find(key);
  return JsonNode(it == value_->end() ? nullptr : &*it, path, file_);
}

JsonNode JsonNode::Element(std::size_t index) const {
  const std::string path = path_ + "[" + std::to_string(index) + "]";
  if (!IsArray() || index >= value_->size()) return JsonNode(nullptr, path, file_);
  return JsonNode(&(*value_)[index], path, file_);
}

Status JsonNode::Expected(const std::string& what) const {
  return Error("expected " + what + ", got " + Describe());
}

Status JsonNode::Error(const std::string& message) const {
  return JsonError(*file_, Path(), message);
}

Status JsonError(const std::string& file, const std::string& path, const std::string& message) {
  return Status::Error(SingleLine((file.empty() ? "" : file + ": ") + path + ": " + message));
}

StatusOr<json> ParseJson(const std::string& text, const std::string& file) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    return Status::Error(SingleLine(file + ": not valid JSON: " + e.what()));
  }
}

StatusOr<json> ParseJsonFile(const std::string& path) {
  StatusOr<std::string> text = ReadTextFile(path);
  ROBOCAL_RETURN_IF_ERROR(text.status());
  return ParseJson(*text, path);
}

std::string JsonNode::Describe() const {
  if (!Exists()) return "nothing (the field is missing)";
  const json& v = *value_;
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "the number " + v.dump();
    case json::value_t::string: {
      std::string text = v.dump();
      if (text.size() > 80) text = text.substr(0, 76) + "...\"";
      return "the string " + text;
    }
    case json::value_t::array:
      return v.empty() ? "an empty array"
                       : "an array of " + std::to_string(v.size()) +
                             (v.size() == 1 ? " element" : " elements");
    case json::value_t::object: return v.empty() ? "an empty object" : "an object";
    default: return "a value of an unsupported type";
  }
}

Status JsonNode::ExpectObject(const std::vector<std::string>& allowed) const {
  if (!IsObject()) return Expected("an object");
  for (const auto& item : value_->items()) {
    bool known = false;
    for (const std::string& key : allowed) known = known || key == item.key();
    if (!known) {
      return Field(item.key()).Error("expected one of the keys " + JoinNames(allowed) +
                                     ", got an unknown key");
    }
  }
  return Status::Ok();
}

Status JsonNode::ExpectArray(const std::string& what, int size) const {
  if (size < 0) {
    if (!IsArray()) return Expected("an array of " + what);
    return Status::Ok();
  }
  if (!IsArray() || value_->size() != static_cast<std::size_t>(size)) {
    return Expected("an array of " + std::to_string(size) + " " + what);
  }
  return Status::Ok();
}

Status JsonNode::ReadNumber(double* out) const {
  if (!IsNumber()) return Expected("a number");
  const double value = value_->get<double>();
  if (!std::isfinite(value)) return Expected("a finite number");
  *out = value;
  return Status::Ok();
}

Status JsonNode::ReadPositiveNumber(double* out) const {
  double value = 0.0;
  if (!IsNumber() || !ReadNumber(&value).ok() || value <= 0.0) {
    return Expected("a positive number");
  }
  *out = value;
  return Status::Ok();
}

Status JsonNode::ReadInt(int* out) const {
  if (!IsNumber()) return Expected("an integer");
  const double value = value_->get<double>();
  if (!std::isfinite(value) || std::floor(value) != value || std::abs(value) > 2.0e9) {
    return Expected("an integer");
  }
  *out = static_cast<int>(value);
  return Status::Ok();
}

Status JsonNode::ReadPositiveInt(int* out) const {
  int value = 0;
  if (!ReadInt(&value).ok() || value <= 0) return Expected("a positive integer");
  *out = value;
  return Status::Ok();
}

Status JsonNode::ReadString(std::string* out) const {
  if (!IsString() || value_->get_ref<const std::string&>().empty()) {
    return Expected("a non-empty string");
  }
  *out = value_->get<std::string>();
  return Status::Ok();
}

Status JsonNode::ReadText(std::string* out) const {
  if (!IsString()) return Expected("a string");
  *out = value_->get<std::string>();
  return Status::Ok();
}

Status JsonNode::ReadBool(bool* out) const {
  if (!Exists() || !value_->is_boolean()) return Expected("true or false");
  *out = value_->get<bool>();
  return Status::Ok();
}

Status JsonNode::ReadChoice(const std::vector<std::string>& choices, std::string* out) const {
  std::vector<std::string> quoted;
  for (const std::string& choice : choices) {
    if (IsString() && value_->get_ref<const std::string&>() == choice) {
      *out = choice;
      return Status::Ok();
    }
    quoted.push_back("\"" + choice + "\"");
  }
  return Expected(choices.size() == 1 ? quoted[0] : "one of " + JoinNames(quoted));
}

Status JsonNode::ReadIntArray(int size, int min, int max, const std::string& what,
                              std::vector<int>* out) const {
  if (!IsArray() || Size() != static_cast<std::size_t>(size)) return Expected(what);
  std::vector<int> values(Size(), 0);
  for (std::size_t i = 0; i < Size(); ++i) {
    const json& element = (*value_)[i];
    if (!element.is_number_integer() || element.get<long long>() < min ||
        element.get<long long>() > max) {
      return Expected(what);
    }
    values[i] = element.get<int>();
  }
  *out = std::move(values);
  return Status::Ok();
}

Status JsonNode::ReadNumberOrNull(double if_null, double* out) const {
  if (Exists() && value_->is_null()) {
    *out = if_null;
    return Status::Ok();
  }
  return ReadNumber(out);
}

Status JsonNode::ReadTextList(std::vector<std::string>* out) const {
  ROBOCAL_RETURN_IF_ERROR(ExpectArray("strings"));
  out->assign(Size(), std::string());
  for (std::size_t i = 0; i < Size(); ++i) ROBOCAL_RETURN_IF_ERROR(Element(i).ReadText(&(*out)[i]));
  return Status::Ok();
}

Status JsonNode::ReadSquareMatrix(int size, std::vector<std::vector<double>>* rows) const {
  const std::string what = std::to_string(size) + " x " + std::to_string(size) + " numbers";
  if (!IsArray() || Size() != static_cast<std::size_t>(size)) return Expected(what);
  rows->assign(size, std::vector<double>());
  for (int i = 0; i < size; ++i) {
    ROBOCAL_RETURN_IF_ERROR(Element(i).ReadNumberArray(size, &(*rows)[i]));
  }
  return Status::Ok();
}

Status JsonNode::ReadStringList(std::vector<std::string>* out) const {
  ROBOCAL_RETURN_IF_ERROR(ExpectArray("strings"));
  out->clear();
  for (std::size_t i = 0; i < Size(); ++i) {
    std::string name;
    ROBOCAL_RETURN_IF_ERROR(Element(i).ReadString(&name));
    out->push_back(name);
  }
  return Status::Ok();
}

Status JsonNode::ReadNumberArray(int size, std::vector<double>* out) const {
  ROBOCAL_RETURN_IF_ERROR(ExpectArray("numbers", size));
  out->assign(Size(), 0.0);
  for (std::size_t i = 0; i < Size(); ++i) {
    ROBOCAL_RETURN_IF_ERROR(Element(i).ReadNumber(&(*out)[i]));
  }
  return Status::Ok();
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

}  // namespace robocal::internal
