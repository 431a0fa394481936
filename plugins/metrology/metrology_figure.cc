#include "metrology_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace robocal::metrology {
namespace {

constexpr double kWidth = 760, kPanelHeight = 240, kLeft = 70, kRight = 20, kTop = 30, kBottom = 40;
const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// One panel: values[k] at column capture[k], y from 0 to the largest value;
// rejected values (the gross-error test) drawn as grey crosses, outside the RMS.
void Panel(std::ostringstream& svg, double top, const std::string& title, const std::string& unit,
           const std::vector<int>& capture, const std::vector<double>& values,
           const std::vector<int>& colour, const std::vector<bool>& rejected, int num_captures) {
  double max_value = 0.0, square_sum = 0.0;
  int kept = 0;
  for (size_t k = 0; k < values.size(); ++k) {
    if (rejected[k]) continue;
    max_value = std::max(max_value, values[k]);
    square_sum += values[k] * values[k];
    ++kept;
  }
  const double rms = kept == 0 ? 0.0 : std::sqrt(square_sum / kept);
  if (!(max_value > 0.0)) max_value = 1.0;
  const double height = kPanelHeight - kTop - kBottom;
  const double plot_width = kWidth - kLeft - kRight;
  const auto x = [&](int j) { return kLeft + plot_width * (j + 0.5) / std::max(1, num_captures); };
  const auto y = [&](double v) { return top + kTop + height * (1.0 - v / (1.05 * max_value)); };
  svg << "<text x=\"" << kLeft << "\" y=\"" << top + 18 << "\" font-size=\"13\">" << title << "</text>\n";
  svg << "<rect x=\"" << kLeft << "\" y=\"" << top + kTop << "\" width=\"" << plot_width << "\" height=\""
      << height << "\" fill=\"none\" stroke=\"#888\"/>\n";
  for (int tick = 0; tick <= 4; ++tick) {
    const double v = 1.05 * max_value * tick / 4.0;
    svg << "<text x=\"" << kLeft - 6 << "\" y=\"" << y(v) + 4 << "\" font-size=\"10\" text-anchor=\"end\">"
        << Format("%.3g", v) << "</text>\n";
  }
  svg << "<text x=\"14\" y=\"" << top + kTop + height / 2 << "\" font-size=\"11\" transform=\"rotate(-90 14 "
      << top + kTop + height / 2 << ")\" text-anchor=\"middle\">" << unit << "</text>\n";
  for (int j = 0; j < num_captures; j += std::max(1, num_captures / 10)) {
    svg << "<text x=\"" << x(j) << "\" y=\"" << top + kTop + height + 14
        << "\" font-size=\"10\" text-anchor=\"middle\">" << j << "</text>\n";
  }
  svg << "<text x=\"" << kLeft + plot_width / 2 << "\" y=\"" << top + kPanelHeight - 8
      << "\" font-size=\"11\" text-anchor=\"middle\">capture</text>\n";
  for (size_t k = 0; k < values.size(); ++k) {
    if (rejected[k]) {
      // Off the scale of the kept values: at the top edge, with its value.
      const double cx = x(capture[k]), cy = y(std::min(values[k], 1.05 * max_value));
      svg << "<path class=\"rejected\" d=\"M" << cx - 4 << " " << cy - 4 << " L" << cx + 4 << " "
          << cy + 4 << " M" << cx - 4 << " " << cy + 4 << " L" << cx + 4 << " " << cy - 4
          << "\" stroke=\"#777\" stroke-width=\"1.5\"><title>rejected: " << Format("%.4g", values[k])
          << " " << unit << "</title></path>\n";
      continue;
    }
    svg << "<circle class=\"residual\" cx=\"" << x(capture[k]) << "\" cy=\"" << y(values[k])
        << "\" r=\"3\" fill=\"" << kColours[colour[k] % 6] << "\"/>\n";
  }
  svg << "<line x1=\"" << kLeft << "\" x2=\"" << kLeft + plot_width << "\" y1=\"" << y(rms) << "\" y2=\""
      << y(rms) << "\" stroke=\"#444\" stroke-dasharray=\"5,4\"/>\n";
  svg << "<text x=\"" << kLeft + plot_width - 4 << "\" y=\"" << y(rms) - 4
      << "\" font-size=\"10\" text-anchor=\"end\">RMS " << Format("%.3g", rms) << " " << unit << "</text>\n";
}

}  // namespace

std::string ResidualFigureSvg(const MetrologyCalibration& calibration, const MetrologyDataset& dataset) {
  const bool points = dataset.sensor.kind == MetrologyKind::kTrackerPoints;
  std::vector<int> capture, colour;
  std::vector<bool> rejected;
  std::vector<double> position_um, rotation_arcsec;
  for (const MetrologyResidual& r : calibration.residuals) {
    capture.push_back(r.capture);
    rejected.push_back(r.rejected);
    colour.push_back(std::max(0, r.reflector));
    position_um.push_back(r.error.head<3>().norm() * 1e6);
    if (r.error.size() == 6) rotation_arcsec.push_back(r.error.tail<3>().norm() * 180.0 / M_PI * 3600.0);
  }
  const int num_captures = static_cast<int>(dataset.captures.size());
  const int panels = points ? 1 : 2;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\""
      << panels * kPanelHeight + 20 << "\" font-family=\"sans-serif\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  Panel(svg, 0,
        points ? "Reflector position residuals per capture |p(x^) - p^| (colour: reflector)"
               : "Body position residuals per capture |t(x^) - t^|",
        "um", capture, position_um, colour, rejected, num_captures);
  if (!points) {
    Panel(svg, kPanelHeight, "Body rotation residuals per capture angle(R^T R(x^))", "arcsec", capture,
          rotation_arcsec, colour, rejected, num_captures);
  }
  if (points) {
    for (size_t k = 0; k < dataset.sensor.reflectors.size(); ++k) {
      svg << "<text x=\"" << kWidth - kRight - 60 * (dataset.sensor.reflectors.size() - k) << "\" y=\"18\" "
          << "font-size=\"11\" fill=\"" << kColours[k % 6] << "\">" << dataset.sensor.reflectors[k].name
          << "</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace robocal::metrology
