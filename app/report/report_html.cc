#include "report_html.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace robocal::report {
namespace {

using nlohmann::json;

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 2em auto; max-width: 1320px; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.5em 0; }
td, th { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
th { background: #f0f0f0; } td.name, th.name { text-align: left; font-family: monospace; }
tr.fixed td { color: #888; font-style: italic; }
.bad { color: #b00; font-weight: bold; } .good { color: #070; }
figure { margin: 1.2em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.95em; color: #444; margin-top: 0.3em; }
ul.notes li { margin: 0.2em 0; }
)";

// 6 significant digits, as the page shows numbers.
std::string Shown(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "NaN" : (value > 0 ? "inf" : "-inf");
  char text[64];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

// `value` at the JSON pointer-like dotted path `key` of `report`, or null.
const json& At(const json& report, const std::string& key) {
  static const json kNull;
  const json* node = &report;
  std::istringstream parts(key);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node->is_object() || !node->contains(part)) return kNull;
    node = &(*node)[part];
  }
  return *node;
}

// A key number: the tagged span, or "–" when report.json has no value.
std::string Value(const json& report, const std::string& key, double scale = 1.0,
                  const std::string& unit = "") {
  const json& value = At(report, key);
  std::string shown;
  if (value.is_boolean()) {
    shown = value.get<bool>() ? "yes" : "no";
  } else if (value.is_number_integer()) {
    shown = std::to_string(value.get<long long>());
  } else if (value.is_number()) {
    shown = Shown(scale * value.get<double>());
  } else {
    return "<span class=\"value missing\" data-key=\"" + HtmlEscape(key) + "\">–</span>";
  }
  std::string out = "<span class=\"value\" data-key=\"" + HtmlEscape(key) + "\" data-value=\"" +
                    HtmlEscape(value.dump()) + "\"" +
                    (scale != 1.0 ? " data-scale=\"" + Shown(scale) + "\"" : "") + ">" +
                    HtmlEscape(shown) + "</span>";
  if (!unit.empty()) out += " " + HtmlEscape(unit);
  return out;
}

std::string Text(const json& value) {
  if (value.is_string()) return HtmlEscape(value.get<std::string>());
  if (value.is_null()) return "–";
  if (value.is_number_float()) return HtmlEscape(Shown(value.get<double>()));
  return HtmlEscape(value.dump());
}

void KeyNumbers(const json& report, std::ostringstream& page) {
  page << "<h2 id=\"summary\">Key numbers</h2>\n<table class=\"key-numbers\">\n";
  auto row = [&](const std::string& label, const std::string& cell) {
    page << "<tr><th class=\"name\">" << label << "</th><td>" << cell << "</td></tr>\n";
  };
  const json& converged = At(report, "summary.converged");
  std::string converged_cell = Value(report, "summary.converged");
  if (converged.is_boolean() && !converged.get<bool>()) {
    converged_cell = "<span class=\"bad\">" + converged_cell + "</span>";
  }
  // 3D sensors: sigma0 in its unit (m) and the RMS point-to-plane distance.
  const bool scans = At(report, "summary.rms_distance_mm").is_number();
  const json& sigma0_unit = At(report, "summary.sigma0_unit");
  row("σ̂<sub>0</sub> (a posteriori standard deviation of unit weight)",
      Value(report, "summary.sigma0", 1.0,
            sigma0_unit.is_string() ? sigma0_unit.get<std::string>() : ""));
  row("redundancy r = n<sub>l</sub> − n<sub>x</sub>", Value(report, "summary.redundancy"));
  row("observations n<sub>l</sub>", Value(report, "summary.num_observations"));
  if (scans) {
    row("RMS point-to-plane distance", Value(report, "summary.rms_distance_mm", 1.0, "mm"));
  } else {
    row("RMS residual", Value(report, "summary.rms_px", 1.0, "px"));
    row("largest residual", Value(report, "summary.max_residual_px", 1.0, "px"));
  }
  row("converged", converged_cell);
  row("iterations", Value(report, "summary.iterations"));
  row("parameters estimated / in the table",
      Value(report, "summary.num_estimated") + " / " + Value(report, "summary.num_parameters"));
  page << "</table>\n";

  if (!At(report, "evaluation").is_object()) return;
  page << "<h3>Evaluation: nominal vs calibrated (paper Section 7.1)</h3>\n"
       << "<table class=\"evaluation\"><tr><th class=\"name\">metric</th><th>nominal</th>"
       << "<th>calibrated</th></tr>\n";
  // E_RMS in px (cameras) or mm (3D sensors), whichever report.json holds.
  const bool rms_in_mm = At(report, "evaluation.calibrated.E_RMS_mm").is_number();
  const char* metrics[3][2] = {{rms_in_mm ? "E_RMS_mm" : "E_RMS_px",
                                rms_in_mm ? "E<sub>RMS</sub> [mm]" : "E<sub>RMS</sub> [px]"},
                               {"E_T_mm", "E<sub>T</sub> [mm]"},
                               {"E_R_deg", "E<sub>R</sub> [deg]"}};
  for (const auto& metric : metrics) {
    page << "<tr><th class=\"name\">" << metric[1] << "</th><td>"
         << Value(report, std::string("evaluation.nominal.") + metric[0]) << "</td><td>"
         << Value(report, std::string("evaluation.calibrated.") + metric[0]) << "</td></tr>\n";
  }
  page << "</table>\n<p>poses: " << Value(report, "evaluation.poses") << "; file "
       << Text(At(report, "evaluation.file")) << "</p>\n";
}

std::string Significance(const json& row) {
  if (!row.value("estimated", false)) return "fixed";
  if (row.value("highly_significant", json()).is_boolean() && row["highly_significant"].get<bool>()) {
    return "highly significant";
  }
  if (row.value("significant", json()).is_boolean()) {
    return row["significant"].get<bool>() ? "significant" : "not significant";
  }
  return "–";
}

void ParameterTable(const json& report, std::ostringstream& page) {
  const json& rows = At(report, "parameters");
  page << "<h2 id=\"parameters\">Parameters</h2>\n";
  const json& f01 = At(report, "summary.F_threshold.alpha_0.01");
  page << "<p>T = x̂² / σ̂<sub>x̂</sub>² (Grün's test); significant when T &gt; F(0.99; 1, r)";
  if (f01.is_number()) page << " = " << Shown(f01.get<double>());
  page << ", highly significant above F(0.999; 1, r). Values in SI units (column unit); fixed "
          "parameters keep their start value and are shown in grey.</p>\n";
  page << "<table class=\"parameters\">\n<tr><th class=\"name\">name</th><th>value</th><th>σ</th>"
          "<th>unit</th><th>T</th><th>significance</th></tr>\n";
  for (size_t k = 0; rows.is_array() && k < rows.size(); ++k) {
    const json& row = rows[k];
    const bool estimated = row.value("estimated", false);
    page << "<tr class=\"" << (estimated ? "estimated" : "fixed") << "\"><td class=\"name\">"
         << Text(row.value("name", json())) << "</td><td>" << Text(row.value("value", json()))
         << "</td><td>" << Text(row.value("std", json())) << "</td><td>"
         << Text(row.value("unit", json(""))) << "</td><td>" << Text(row.value("T", json()))
         << "</td><td>" << HtmlEscape(Significance(row)) << "</td></tr>\n";
  }
  page << "</table>\n";
}

void Notes(const json& report, std::ostringstream& page) {
  const json& warnings = At(report, "warnings");
  const json& notes = At(report, "notes");
  const json& rejected = At(report, "rejected");
  page << "<h2 id=\"notes\">Warnings and notes</h2>\n";
  if ((!warnings.is_array() || warnings.empty()) && (!notes.is_array() || notes.empty())) {
    page << "<p>none</p>\n";
  }
  if (warnings.is_array() && !warnings.empty()) {
    page << "<p>from the calibration:</p>\n<ul class=\"notes warnings\">\n";
    for (const json& line : warnings) page << "<li>" << Text(line) << "</li>\n";
    page << "</ul>\n";
  }
  if (notes.is_array() && !notes.empty()) {
    page << "<p>from the report:</p>\n<ul class=\"notes\">\n";
    for (const json& line : notes) page << "<li>" << Text(line) << "</li>\n";
    page << "</ul>\n";
  }
  if (rejected.is_array() && !rejected.empty()) {
    page << "<h3>Rejected gross errors</h3>\n<table class=\"rejected\"><tr><th>capture</th>"
            "<th class=\"name\">label</th><th>point</th><th>T</th><th>critical</th>"
            "<th class=\"name\">reason</th></tr>\n";
    for (const json& row : rejected) {
      page << "<tr><td>" << Text(row.value("capture", json())) << "</td><td class=\"name\">"
           << Text(row.value("label", json(""))) << "</td><td>"
           << Text(row.value("point_id", json())) << "</td><td>" << Text(row.value("T", json()))
           << "</td><td>" << Text(row.value("critical", json())) << "</td><td class=\"name\">"
           << Text(row.value("reason", json(""))) << "</td></tr>\n";
    }
    page << "</table>\n";
  }
}

void Figures(const json& report, std::ostringstream& page) {
  const json& figures = At(report, "figures");
  page << "<h2 id=\"figures\">Figures</h2>\n";
  for (size_t k = 0; figures.is_array() && k < figures.size(); ++k) {
    const json& figure = figures[k];
    const std::string file = figure.value("file", "");
    page << "<figure id=\"figure-" << k + 1 << "\"><img src=\"" << HtmlEscape(file) << "\" alt=\""
         << HtmlEscape(figure.value("title", file)) << "\">\n<figcaption><b>Figure " << k + 1
         << ": " << HtmlEscape(figure.value("title", "")) << ".</b> "
         << HtmlEscape(figure.value("caption", "")) << "</figcaption></figure>\n";
  }
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ReportHtml(const json& report) {
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>robocal calibration report</title>\n<style>" << kStyle << "</style>\n</head>\n"
       << "<body>\n<h1>robocal calibration report</h1>\n<p>result: <code>"
       << Text(At(report, "result")) << "</code></p>\n"
       << "<p><a href=\"#summary\">key numbers</a> · <a href=\"#parameters\">parameters</a> · "
          "<a href=\"#notes\">warnings and notes</a> · <a href=\"#figures\">figures</a> · "
          "<a href=\"report.json\">report.json</a></p>\n";
  KeyNumbers(report, page);
  ParameterTable(report, page);
  Notes(report, page);
  Figures(report, page);
  page << "</body>\n</html>\n";
  return page.str();
}

}  // namespace robocal::report
