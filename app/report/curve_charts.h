// Line charts of measured curves, one panel per quantity, for the bench
// figures (`robocal bench paper-camera`: parameter error and mean E_RMS
// against noise, error factor or number of poses, paper Figs. 9-12). Each
// panel: title, axes with units, legend, one line with point markers per
// series. Needs an X display (OffscreenDisplay) like every report figure.
#pragma once

#include <string>
#include <vector>

#include "robocal/status.h"
#include "colours.h"

namespace robocal::report {

struct CurveSeries {
  std::string name;
  std::vector<double> xs;
  std::vector<double> ys;
  Rgb colour = {31, 119, 180};
};

struct CurvePanel {
  std::string title;
  std::string x_title;  // with the unit, e.g. "noise [px]"
  std::string y_title;
  std::vector<CurveSeries> series;
};

// Panels side by side under `title`; an error when no panel has a point.
Status RenderCurvePanels(const std::string& title, const std::vector<CurvePanel>& panels,
                         const std::string& png_path);

}  // namespace robocal::report
