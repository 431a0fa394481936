// The colours the report figures share (no VTK here, so tests can name
// them): 8-bit RGB, and one colour per station (matplotlib's tab10 order).
#pragma once

#include <array>

namespace robocal::report {

using Rgb = std::array<unsigned char, 3>;

// Colour of station l: blue, orange, green, red, purple, brown, repeating.
Rgb StationColour(int station);

}  // namespace robocal::report

namespace robocal::report {

// The scan drawn in the 3D cell (3D sensors).
constexpr Rgb kScanMagenta = {200, 30, 180};

}  // namespace robocal::report
