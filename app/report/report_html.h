// index.html of the report folder (docs/report.md "index.html"): one
// self-contained page made from report.json alone, so that every number on
// the page is the number in report.json. No script, no network, no external
// font or style sheet; the figures are the PNGs beside it, referenced by
// relative path. Every string that comes from an input file is HTML-escaped.
//
// Each key number is an element <span class="value" data-key="K"
// data-value="JSON">shown</span>, where JSON is the exact JSON text of the
// value in report.json at key path K ("summary.sigma0", ...), and `shown` is
// that value rounded to 6 significant digits (the page test compares both).
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace robocal::report {

// "&", "<", ">", '"' and "'" as entities; everything else unchanged.
std::string HtmlEscape(const std::string& text);

// The page for a report.json document (RenderReport's).
std::string ReportHtml(const nlohmann::json& report);

}  // namespace robocal::report
