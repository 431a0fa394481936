// Fuzz target: the halcon_circles target definition (docs/targets.md),
// ParseCircleTarget on the input; a definition that parses also builds its
// plate, looks up every control point on the lattice and samples the
// reflectance there.
#include "circle_target.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto definition =
      robocal::circles::ParseCircleTarget(robocal::fuzz::AsText(data, size), "target.json");
  if (definition.ok()) {
    const robocal::circles::CirclePlate plate(std::move(*definition));
    for (const auto& point : plate.control_points()) {
      (void)plate.IdAt(plate.LatticeOf(point.id));
      (void)plate.Reflectance(point.p_w.x(), point.p_w.y());
    }
  }
  return 0;
}
