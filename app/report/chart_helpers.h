// Shared pieces of the 2D report figures drawn with VTK's chart API: a
// profile (binned mean with a band of +-2 standard errors) added to a chart, and writing a
// context view to a PNG.
#pragma once

#include <string>
#include <vector>

#include "residual_profiles.h"
#include "robocal/status.h"
#include "colours.h"

class vtkChartXY;
class vtkContextView;

namespace robocal::report {

// Adds `name` as a line through the bin means and "name +-2 s.e." as a band
// (translucent area) of +-2 standard errors of the mean, 2 std / sqrt(n):
// where the band leaves zero the mean residual is systematic (about 95 %
// confidence). No-op for no bins.
void AddProfile(vtkChartXY* chart, const std::vector<ProfileBin>& bins, const std::string& name,
                const Rgb& colour);

// A white context view of width x height px, offscreen.
void SetUpContextView(vtkContextView* view, int width, int height);

// Adds a title line at the top of a context view (for chart matrices).
void AddViewTitle(vtkContextView* view, const std::string& title, int height);

Status WriteViewPng(vtkContextView* view, const std::string& png_path);

// Fixed-point text of `value` with `digits` decimals.
std::string FixedText(double value, int digits);

}  // namespace robocal::report
