#include "report_renderer.h"

#include <filesystem>
#include <system_error>

#include <nlohmann/json.hpp>

#include "offscreen_display.h"
#include "residual_plots.h"
#include "residual_statistics.h"
#include "robocal/file_io.h"
#include "scene_view.h"

namespace robocal::report {
namespace {

template <typename T>
nlohmann::json OptionalJson(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json SummaryJson(const ReportInput& input) {
  nlohmann::json summary;
  summary["sigma0"] = OptionalJson(input.sigma0);
  summary["redundancy"] = OptionalJson(input.redundancy);
  summary["iterations"] = OptionalJson(input.iterations);
  summary["converged"] = OptionalJson(input.converged);
  summary["rms_px"] = OptionalJson(input.rms_px);
  summary["num_observations"] = OptionalJson(input.num_observations);
  summary["num_residual_points"] = input.residuals.size();
  summary["max_residual_px"] = MaxResidualPx(input.residuals);
  int estimated = 0;
  for (const ParameterRow& row : input.parameters) estimated += row.estimated ? 1 : 0;
  summary["num_parameters"] = input.parameters.size();
  summary["num_estimated"] = estimated;
  return summary;
}

nlohmann::json ParametersJson(const ReportInput& input) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ParameterRow& row : input.parameters) {
    rows.push_back({{"name", row.name},
                    {"value", row.value},
                    {"std", OptionalJson(row.std)},
                    {"unit", row.unit},
                    {"estimated", row.estimated},
                    {"T", OptionalJson(row.T)}});
  }
  return rows;
}

}  // namespace

Status RenderReport(const ReportInput& input, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Status::Error(out_dir + ": cannot create directory: " + ec.message());

  OffscreenDisplay display;
  ROBOCAL_RETURN_IF_ERROR(display.Acquire());

  nlohmann::json report;
  report["format"] = "robocal-report";
  report["version"] = 1;
  report["result"] = std::filesystem::absolute(input.result_file).lexically_normal().string();
  report["summary"] = SummaryJson(input);
  report["parameters"] = ParametersJson(input);
  report["display"] = display.started_xvfb() ? "own Xvfb " + display.display() : display.display();
  nlohmann::json images = nlohmann::json::object();
  nlohmann::json notes = input.notes;

  struct Image {
    const char* file;
    Status (*render)(const ReportInput&, const std::string&, nlohmann::json*);
  };
  const Image kImages[] = {{"scene.png", &RenderScene},
                           {"residuals_per_image.png", &RenderRmsPerImage},
                           {"residual_vectors.png", &RenderResidualVectors},
                           {"residual_field.png", &RenderResidualField}};
  for (const Image& image : kImages) {
    const std::string path = (std::filesystem::path(out_dir) / image.file).string();
    nlohmann::json details = nlohmann::json::object();
    const Status rendered = image.render(input, path, &details);
    if (rendered.ok()) {
      images[image.file] = details;
    } else {
      notes.push_back(std::string(image.file) + " not rendered: " + rendered.message());
    }
  }
  if (images.empty()) return Status::Error(out_dir + ": no image could be rendered");
  report["images"] = images;
  report["notes"] = notes;
  return WriteFileAtomically((std::filesystem::path(out_dir) / "report.json").string(),
                             report.dump(2) + "\n");
}

}  // namespace robocal::report
