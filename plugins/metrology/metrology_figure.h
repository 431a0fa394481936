// The metrology kind's report figure: the residuals of every capture at x^
// (SVG, no dependency), one column per capture, one dot per observation:
//   tracker_points  |p(x^) - p^| of each reflector (colour per reflector), um
//   tracker_6dof    the position error (um) and, in a second panel, the
//                   rotation error (arc seconds) of each body pose
// with a dashed line at the RMS over the observations kept. A capture that
// stands out (a bumped reflector, a swapped reading) shows as a lone high
// column; those the gross-error test rejected (metrology_gross_errors.h) are
// grey crosses, at the top edge when above the kept values' scale.
#pragma once

#include <string>

#include "metrology_calibration.h"
#include "metrology_dataset.h"

namespace robocal::metrology {

std::string ResidualFigureSvg(const MetrologyCalibration& calibration, const MetrologyDataset& dataset);

}  // namespace robocal::metrology
