#include "robocal/sensor_kind_registry.h"

#include <filesystem>
#include <fstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "robocal/share_files.h"

namespace robocal {
namespace {

std::vector<SensorKindEntry>& Registry() {
  static std::vector<SensorKindEntry> kinds;
  return kinds;
}

// Reads a JSON document up to its top-level "format" string and stops there
// (a camera dataset with inline points is not parsed twice).
class TopLevelFormat : public nlohmann::json_sax<nlohmann::json> {
 public:
  const std::string& format() const { return format_; }

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool string(string_t& value) override {
    if (!format_key_) return Value();
    format_ = value;
    return false;  // found: stop
  }
  bool start_object(std::size_t) override { return Open(); }
  bool start_array(std::size_t) override { return Open() && depth_ > 1; }  // a top-level array: no format
  bool end_object() override { return Close(); }
  bool end_array() override { return Close(); }
  bool key(string_t& name) override {
    format_key_ = depth_ == 1 && name == "format";
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  bool Value() {
    format_key_ = false;
    return depth_ > 0;
  }
  bool Open() {
    format_key_ = false;
    ++depth_;
    return true;
  }
  bool Close() {
    --depth_;
    return depth_ > 0;
  }

  int depth_ = 0;
  bool format_key_ = false;
  std::string format_;
};

// The top-level "format" string of a JSON file, "" when it has none.
std::string FormatOfFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return "";
  std::ifstream stream(path, std::ios::binary);
  if (!stream) return "";
  TopLevelFormat reader;
  nlohmann::json::sax_parse(stream, &reader);
  return reader.format();
}

}  // namespace

const std::vector<SensorKindEntry>& SensorKinds() { return Registry(); }

const SensorKindEntry* FindSensorKindOfDataset(const std::string& path) {
  const std::string format = FormatOfFile(path);
  if (format.empty()) return nullptr;
  for (const SensorKindEntry& kind : Registry()) {
    if (kind.dataset_format == format) return &kind;
  }
  return nullptr;
}

KindScenario FindKindScenario(const std::string& name_or_path) {
  if (Registry().empty()) return {};
  std::vector<std::string> candidates = {name_or_path};
  if (name_or_path.find('/') == std::string::npos) {
    const std::string file = name_or_path.size() > 5 &&
                                     name_or_path.substr(name_or_path.size() - 5) == ".json"
                                 ? name_or_path
                                 : name_or_path + ".json";
    const StatusOr<std::string> shared = FindShareFile("scenarios/" + file);
    if (shared.ok()) candidates.push_back(*shared);
    for (const SensorKindEntry& kind : Registry()) {
      if (!kind.scenario_folder.empty()) candidates.push_back(kind.scenario_folder + "/" + file);
    }
  }
  for (const std::string& path : candidates) {
    const std::string format = FormatOfFile(path);
    if (format.empty()) continue;
    for (const SensorKindEntry& kind : Registry()) {
      if (kind.scenario_format == format) return {&kind, path};
    }
    return {};  // the first readable file decides: another kind's scenario
  }
  return {};
}

const KindImporter* FindKindImporter(const std::string& format) {
  for (const SensorKindEntry& kind : Registry()) {
    for (const KindImporter& importer : kind.importers) {
      if (importer.format == format) return &importer;
    }
  }
  return nullptr;
}

namespace internal {
SensorKindRegistrar::SensorKindRegistrar(SensorKindEntry entry) {
  Registry().push_back(std::move(entry));
}
}  // namespace internal

}  // namespace robocal
