// The colours the report figures share (no VTK here, so tests can name
// them): 8-bit RGB, and one colour per station (matplotlib's tab10 order).
#pragma once

#include <array>

namespace robocal::report {

using Rgb = std::array<unsigned char, 3>;

// Colour of station l: blue, orange, green, red, purple, brown, repeating.
Rgb StationColour(int station);

}  // namespace robocal::report
