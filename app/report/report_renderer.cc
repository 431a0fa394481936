#include "report_renderer.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

#include "correlation_heatmap.h"
#include "evaluation_bars.h"
#include "offscreen_display.h"
#include "profile_charts.h"
#include "report_html.h"
#include "residual_plots.h"
#include "residual_statistics.h"
#include "robocal/file_io.h"
#include "scan_residual_view.h"
#include "vtk_output.h"
#include "scene_view.h"

namespace robocal::report {
namespace {

using RenderFunction =
    std::function<Status(const ReportInput&, const std::string&, nlohmann::json*)>;

struct Figure {
  std::string file;
  std::string title;
  std::string caption;
  RenderFunction render;
};

// Stations that have residuals, sorted.
std::set<int> StationsWithResiduals(const ReportInput& input) {
  std::set<int> stations;
  for (const ResidualRow& row : input.residuals) stations.insert(row.station);
  return stations;
}

const Figure kSceneFigure = {
    "scene.png", "The robot cell",
    "The robot drawn from its forward kinematics with the estimated offsets at one capture "
    "pose (links between successive joint frames, joint axes as cylinders), the flange frame "
    "t and the sensor frame s = the flange pose times the inverse hand-eye pose, a sensor "
    "frustum at every capture pose coloured by station, and the calibration object at each "
    "estimated station pose (base frame b: x red, y green, z blue).",
    &RenderScene};
const Figure kSceneTopFigure = {
    "scene_top.png", "The robot cell from above",
    "The same cell seen along -z of the base frame (x to the right, y up); plates drawn as "
    "outlines so that they hide nothing.",
    &RenderSceneTop};
const Figure kCorrelationFigure = {
    "correlation.png", "Correlation of the estimated parameters",
    "rho_ij = C_xx(i,j) / sqrt(C_xx(i,i) C_xx(j,j)), blue -1, white 0, red +1; pairs with "
    "|rho| > 0.9 carry their value: such parameters are hard to tell apart with these poses.",
    &RenderCorrelationHeatmap};
const Figure kEvaluationFigure = {
    "evaluation.png", "Evaluation: nominal vs calibrated",
    "Mean E_RMS, E_T and E_R (paper Section 7.1) of the nominal and the calibrated model on "
    "the evaluation poses of `robocal evaluate`.",
    &RenderEvaluationBars};

// 3D sensors: no image residuals; the CAD object and a scan in the cell, and
// the scans coloured by their point-to-plane residuals.
std::vector<Figure> ScanFigures() {
  const Figure scene = {
      "scene.png", "The robot cell with the 3D sensor",
      "The robot from its forward kinematics with the estimated offsets at one capture pose, "
      "its flange and sensor frames, a sensor frustum at every capture pose coloured by "
      "station (its opening spanning the drawn scan), the CAD object at each "
      "estimated station pose (faces used by the calibration in the station colour, the others "
      "grey) and the scan of the robot's capture transformed by the calibrated chain "
      "p_b = T_b_t(q) T_s_t^-1 p_s (magenta).",
      &RenderScene};
  const Figure residuals = {
      "scan_residuals.png", "Scans coloured by their point-to-plane residual",
      "The points of every scan in the object frame through the calibrated chain, each "
      "coloured by its signed distance d = n.p - offset to the nearest face used by the "
      "calibration (eq. 28): blue behind, red in front of the face. Noise gives speckle; a "
      "face all red or all blue, or a colour gradient across a face, is a pose or kinematic "
      "error the model does not explain.",
      &RenderScanResiduals};
  return {scene, kSceneTopFigure, residuals, kCorrelationFigure, kEvaluationFigure};
}

// A sensor kind's own figures (ReportInput::kind_figures), written as given,
// between the cell and the correlation matrix.
std::vector<Figure> KindFigures(const ReportInput& input) {
  std::vector<Figure> figures = {kSceneFigure, kSceneTopFigure};
  for (const KindFigure& kind_figure : input.kind_figures) {
    figures.push_back({kind_figure.file, kind_figure.title, kind_figure.caption,
                       [content = kind_figure.content](const ReportInput&, const std::string& path,
                                                       nlohmann::json* summary) {
                         (*summary)["bytes"] = content.size();
                         return WriteFileAtomically(path, content);
                       }});
  }
  figures.push_back(kCorrelationFigure);
  figures.push_back(kEvaluationFigure);
  return figures;
}

std::vector<Figure> Figures(const ReportInput& input) {
  if (input.scans) return ScanFigures();
  if (!input.sensor_kind.empty()) return KindFigures(input);
  std::vector<Figure> figures = {
      kSceneFigure, kSceneTopFigure,
      {"residuals_per_image.png", "RMS residual per image",
       "sqrt(sum |v|^2 / points) of every image; an image far above the others holds a gross "
       "error or a bad joint reading.",
       &RenderRmsPerImage},
      {"residual_vectors.png", "Residual vectors",
       "Every residual v = f(x^) - l at its observed position in the image (x right, y down), "
       "magnified by the factor in the title.",
       &RenderResidualVectors},
      {"residual_field.png", "Residual field",
       "The mean residual per square image cell: noise averages out, an effect the model does "
       "not explain shows as a smooth field.",
       &RenderResidualField}};
  const std::set<int> stations = StationsWithResiduals(input);
  if (stations.size() > 1) {
    for (const int station : stations) {
      figures.push_back({"residual_field_station" + std::to_string(station) + ".png",
                         "Residual field of station " + std::to_string(station),
                         "The residual field of the images of station " + std::to_string(station) +
                             " only: a field that differs between stations points at the object "
                             "or its pose, one shared by all at the camera.",
                         [station](const ReportInput& in, const std::string& path,
                                   nlohmann::json* summary) {
                           return RenderStationResidualField(in, station, path, summary);
                         }});
    }
  }
  figures.push_back(
      {"radial_profile.png", "Radial profile of the residuals",
       "Mean radial component v.(p-c)/r and tangential component of the residuals against the "
       "distance r from the image centre c, in bins, with a band of +-2 standard errors of "
       "the mean: a non-zero radial curve is an unmodelled radial distortion.",
       &RenderRadialProfile});
  figures.push_back(
      {"joint_residuals.png", "Residuals against the joint readings",
       "Mean residual components dx, dy over bins of each joint's reading, with a band "
       "of +-2 standard errors of the mean: a trend against one joint is a kinematic effect "
       "the model misses (e.g. joint elasticity or a gear error).",
       &RenderJointResiduals});
  figures.push_back(kCorrelationFigure);
  figures.push_back(kEvaluationFigure);
  return figures;
}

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
  if (input.rms_distance_m) {
    summary["sigma0_unit"] = input.sigma0_unit;
    summary["rms_distance_mm"] = *input.rms_distance_m * 1e3;
  }
  summary["F_threshold"] = {{"alpha_0.01", OptionalJson(input.F_threshold_01)},
                            {"alpha_0.001", OptionalJson(input.F_threshold_001)}};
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
                    {"T", OptionalJson(row.T)},
                    {"significant", OptionalJson(row.significant)},
                    {"highly_significant", OptionalJson(row.highly_significant)}});
  }
  return rows;
}

nlohmann::json RejectedJson(const ReportInput& input) {
  nlohmann::json rows = nlohmann::json::array();
  for (const RejectedRow& row : input.rejected) {
    rows.push_back({{"capture", row.capture},
                    {"label", row.label},
                    {"point_id", OptionalJson(row.point_id)},
                    {"T", OptionalJson(row.T)},
                    {"critical", OptionalJson(row.critical)},
                    {"reason", row.reason}});
  }
  return rows;
}

nlohmann::json EvaluationJson(const ReportInput& input) {
  if (input.evaluation.empty()) return nullptr;
  nlohmann::json evaluation = {{"file", input.evaluation_file}};
  for (const EvaluationRow& row : input.evaluation) {
    evaluation[row.model] = {{"E_RMS_" + row.E_RMS_unit, row.E_RMS},
                             {"E_T_mm", row.E_T_m * 1e3},
                             {"E_R_deg", row.E_R_rad * 180.0 / M_PI}};
    evaluation["poses"] = row.poses;
  }
  return evaluation;
}

}  // namespace

std::vector<std::string> ReportOutputFiles(const ReportInput& input) {
  std::vector<std::string> files;
  for (const Figure& figure : Figures(input)) files.push_back(figure.file);
  files.push_back("report.json");
  files.push_back("index.html");
  return files;
}

Status RenderReport(const ReportInput& input, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Status::Error(out_dir + ": cannot create directory: " + ec.message());

  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [](Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  const Clock::time_point start = Clock::now();
  OffscreenDisplay display;
  ROBOCAL_RETURN_IF_ERROR(display.Acquire());
  nlohmann::json timings = {{"display", seconds_since(start)}};
  // Every figure renders into one window (vtk_output.h), closed before the display.
  std::optional<FigureWindowScope> shared_window;
  shared_window.emplace();
  nlohmann::json figure_timings = nlohmann::json::object();

  nlohmann::json report;
  report["format"] = "robocal-report";
  report["version"] = 2;
  report["result"] = std::filesystem::absolute(input.result_file).lexically_normal().string();
  report["summary"] = SummaryJson(input);
  report["parameters"] = ParametersJson(input);
  report["warnings"] = input.result_notes;
  report["rejected"] = RejectedJson(input);
  report["evaluation"] = EvaluationJson(input);
  report["display"] = display.started_xvfb() ? "own Xvfb " + display.display() : display.display();
  nlohmann::json images = nlohmann::json::object();
  nlohmann::json figures = nlohmann::json::array();
  nlohmann::json notes = input.notes;

  for (const Figure& figure : Figures(input)) {
    const std::string path = (std::filesystem::path(out_dir) / figure.file).string();
    nlohmann::json details = nlohmann::json::object();
    const Clock::time_point figure_start = Clock::now();
    const Status rendered = figure.render(input, path, &details);
    figure_timings[figure.file] = seconds_since(figure_start);
    if (rendered.ok()) {
      images[figure.file] = details;
      figures.push_back({{"file", figure.file}, {"title", figure.title}, {"caption", figure.caption}});
    } else {
      // Without the folder: the page names its own files (and the folder
      // is a staging folder until the report moves in, staged_folder.h).
      std::string message = rendered.message();
      const std::string prefix = (std::filesystem::path(out_dir) / "").string();
      for (size_t at = message.find(prefix); at != std::string::npos; at = message.find(prefix)) {
        message.erase(at, prefix.size());
      }
      notes.push_back(figure.file + " not rendered: " + message);
    }
  }
  shared_window.reset();
  if (images.empty()) return Status::Error(out_dir + ": no image could be rendered");
  report["images"] = images;
  report["figures"] = figures;
  report["notes"] = notes;
  report["page"] = "index.html";
  timings["figures"] = figure_timings;
  timings["total"] = seconds_since(start);
  report["timings_s"] = timings;
  ROBOCAL_RETURN_IF_ERROR(WriteFileAtomically(
      (std::filesystem::path(out_dir) / "report.json").string(), report.dump(2) + "\n"));
  return WriteFileAtomically((std::filesystem::path(out_dir) / "index.html").string(),
                             ReportHtml(report));
}

}  // namespace robocal::report
