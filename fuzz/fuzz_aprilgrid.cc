// Fuzz target: the apriltag_board definition (docs/targets-apriltag.md):
// Kalibr's AprilGrid YAML or the JSON form, ParseAprilGridDefinition on the
// input. A JSON {"definition_file": ...} resolves against the scratch folder.
#include "aprilgrid_definition.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)robocal::apriltag_board::ParseAprilGridDefinition(
      robocal::fuzz::AsText(data, size), "aprilgrid.yaml", robocal::fuzz::ScratchFolder());
  return 0;
}
