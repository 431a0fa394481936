// The figures of `robocal discover -o DIR` (docs/discovery.md "Figures"),
// drawn offscreen with VTK like every report figure:
//   discovery_scores.png           per iteration, the score of the strongest
//                                  candidates, -log10 p_holm, against the
//                                  threshold -log10 alpha (bars; the winner green,
//                                  named effects blue, generic bases grey)
//   discovery_holdout_rms.png      RMS on the held-out and the fit captures
//                                  after each effect added (iteration 0: baseline)
//   discovery_profiles.png         binned residual profiles with their 95 %
//                                  bands, baseline vs final: the radial profile,
//                                  and for each named joint effect its variable
//   discovery_field_baseline.png,  mean residual per image cell of the fit
//   discovery_field_final.png      captures at the baseline and the final model
// A figure without data (e.g. no iteration) is left out with a note.
#pragma once

#include <string>
#include <vector>

#include "report_input.h"
#include "robocal/discovery.h"
#include "robocal/status.h"
#include "colours.h"

namespace robocal::report {

constexpr Rgb kWinnerGreen = {44, 160, 44};
constexpr Rgb kNamedBlue = {31, 119, 180};
constexpr Rgb kGenericGrey = {150, 150, 150};
constexpr Rgb kThresholdRed = {214, 39, 40};
constexpr Rgb kBaselineOrange = {255, 127, 14};
constexpr Rgb kFinalBlue = {31, 119, 180};

struct DiscoveryFigureInput {
  const DiscoveryReport* report = nullptr;
  double alpha = 0.01;
  // Residuals of the fit captures with their observed positions, baseline and final.
  std::vector<ResidualRow> baseline_residuals, final_residuals;
  int image_width_px = 0, image_height_px = 0;
};

Status RenderDiscoveryScores(const DiscoveryReport& report, double alpha,
                             const std::string& png_path);
Status RenderDiscoveryHoldoutRms(const DiscoveryReport& report, const std::string& png_path);
Status RenderDiscoveryProfiles(const DiscoveryReport& report, const std::string& png_path);

// Every figure into `dir`; the file names written (relative to dir) in
// *written, what was left out and why in *notes. An error only when the
// display cannot be opened or a PNG cannot be written.
Status RenderDiscoveryFigures(const DiscoveryFigureInput& input, const std::string& dir,
                              std::vector<std::string>* written, std::vector<std::string>* notes);

// The files RenderDiscoveryFigures may write (for the output checks of the CLI).
std::vector<std::string> DiscoveryFigureFiles();

}  // namespace robocal::report
