// Internal (not installed): a JSON value together with its path in the
// document, so that every validation error reads
//   "<file>: <json.path>: expected <what>, got <what>"
// (docs/dataset-format.md "Errors"). nlohmann-json stays out of the public
// headers; this header is private to libcal.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "robocal/status.h"

namespace robocal::internal {

class JsonNode {
 public:
  // The document root; its path prints as "top level". `file` may be empty
  // for a fragment that has no file of its own (a plugin's config, handed
  // over as text): its messages then start at the path.
  static JsonNode Root(const nlohmann::json& document, const std::string& file);
  // A value at `path` inside its document ("" = top level), e.g. an inline
  // "robot" object handed to a reader of its own.
  static JsonNode At(const nlohmann::json& value, const std::string& path, const std::string& file);

  bool Exists() const { return value_ != nullptr; }
  const nlohmann::json& Value() const;  // ROBOCAL_CHECKs Exists()
  std::string Path() const { return path_.empty() ? "top level" : path_; }
  const std::string& File() const { return *file_; }

  // The member `key` ("a.b"), absent when this is not an object or lacks it.
  JsonNode Field(const std::string& key) const;
  // The array element `index` ("a[3]"), absent when out of range.
  JsonNode Element(std::size_t index) const;
  bool Has(const std::string& key) const { return Field(key).Exists(); }

  bool IsObject() const { return Exists() && value_->is_object(); }
  bool IsArray() const { return Exists() && value_->is_array(); }
  bool IsString() const { return Exists() && value_->is_string(); }
  bool IsNumber() const { return Exists() && value_->is_number(); }
  std::size_t Size() const { return Exists() ? value_->size() : 0; }

  // "<file>: <path>: expected <what>, got <Describe()>".
  Status Expected(const std::string& what) const;
  // "<file>: <path>: <message>".
  Status Error(const std::string& message) const;
  // What this value is, for the "got ..." part: "nothing (the field is
  // missing)", "null", "true", "the number 2.5", "the string \"ur5\"",
  // "an array of 3 elements", "an object".
  std::string Describe() const;

  // An object whose keys are all in `allowed`; an unknown key is reported at
  // its own path ("stations[0].captures[2].joint_deg").
  Status ExpectObject(const std::vector<std::string>& allowed) const;
  // An array; with `size` >= 0, of exactly that many elements. `what` names
  // the elements, e.g. "numbers" -> "expected an array of 6 numbers".
  Status ExpectArray(const std::string& what, int size = -1) const;

  // Scalars. Numbers must be finite; integers must have an integral value.
  Status ReadNumber(double* out) const;
  Status ReadPositiveNumber(double* out) const;
  Status ReadInt(int* out) const;
  Status ReadPositiveInt(int* out) const;
  Status ReadString(std::string* out) const;  // non-empty
  Status ReadText(std::string* out) const;    // any string, also empty
  Status ReadBool(bool* out) const;           // true or false
  // One of the strings `choices`; else "expected one of \"a\", \"b\"".
  Status ReadChoice(const std::vector<std::string>& choices, std::string* out) const;
  // An array of `size` integers (integral JSON numbers) in min..max; else
  // "expected <what>" (what names the whole array, e.g. "[width, height] in pixels").
  Status ReadIntArray(int size, int min, int max, const std::string& what,
                      std::vector<int>* out) const;
  // A number, or null -> `if_null` (files write NaN and infinity as null).
  Status ReadNumberOrNull(double if_null, double* out) const;
  Status ReadStringList(std::vector<std::string>* out) const;  // array of non-empty strings
  Status ReadNumberArray(int size, std::vector<double>* out) const;  // size < 0: any length
  Status ReadTextList(std::vector<std::string>* out) const;  // array of strings, empty allowed
  // A size x size array of arrays of numbers (row major).
  Status ReadSquareMatrix(int size, std::vector<std::vector<double>>* rows) const;
  // An array of objects: `read(element)` (returning a Status) for each
  // element in order, stopping at the first error; else "expected
  // <array_what>" here or "expected <object_what>" at the element ("a[3]").
  template <typename Read>
  Status ReadObjectArray(const std::string& array_what, const std::string& object_what,
                         const Read& read) const {
    if (!IsArray()) return Expected(array_what);
    for (std::size_t k = 0; k < Size(); ++k) {
      const JsonNode item = Element(k);
      if (!item.IsObject()) return item.Expected(object_what);
      ROBOCAL_RETURN_IF_ERROR(read(item));
    }
    return Status::Ok();
  }

 private:
  JsonNode(const nlohmann::json* value, std::string path, const std::string* file)
      : value_(value), path_(std::move(path)), file_(file) {}

  const nlohmann::json* value_ = nullptr;
  std::string path_;
  const std::string* file_ = nullptr;  // owned by the caller, outlives the node
};

// "<file>: <path>: <message>" ("<path>: <message>" when file is empty), on one
// line: the one form of the messages above, also for a caller that holds a
// path but no node any more (e.g. values read earlier from "parameters[3]").
Status JsonError(const std::string& file, const std::string& path, const std::string& message);

// `text` parsed; "<file>: not valid JSON: <what>" when it is not.
StatusOr<nlohmann::json> ParseJson(const std::string& text, const std::string& file);
// The file at `path` read and parsed.
StatusOr<nlohmann::json> ParseJsonFile(const std::string& path);

// Joins the strings with ", " (for "expected one of a, b, c").
std::string JoinNames(const std::vector<std::string>& names);

using robocal::SingleLine;  // robocal/status.h

}  // namespace robocal::internal
