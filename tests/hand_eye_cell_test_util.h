// A simulated hand-eye cell written as another tool would leave it: rendered
// images and the flange poses T_b_t of each (tests/data/industrial_calibration/
// cell.json, a camera on a UR5e looking at a 7 x 9 modified circle grid, no
// joint errors, so that the poses are exact). Shared by the importers' tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "robocal/calibration.h"
#include "robocal/rigid3.h"
#include "robocal/simulator.h"

namespace robocal::hand_eye_test {

struct RenderedCell {
  Simulation simulation;            // its truth is what an import must recover
  std::vector<std::string> images;  // absolute paths, <dir>/images/<k>.png
  std::vector<Rigid3d> T_b_t;       // the flange in the base frame, one per image
  std::string target_definition;    // the grid's halcon_circles definition
};

// The cell folder (tests/data/industrial_calibration).
std::string CellDir();

// Renders the cell of `seed` into `dir`/images (gtest assertions on failure).
void RenderCell(std::uint64_t seed, const std::string& dir, RenderedCell* cell);

// The truth's sy (the pixel pitch an import must assume for c, sx to be
// comparable with the truth).
double TruthPixelPitch(const SystemState& truth);

// Every estimated parameter of `result` within 3 sigma of the truth (angles
// wrapped); returns how many were compared.
int ExpectWithinThreeSigma(const CalibrationResult& result, const SystemState& truth,
                           const std::string& label);

}  // namespace robocal::hand_eye_test
