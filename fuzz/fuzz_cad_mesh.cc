// Fuzz target: the cad_frustum target definition (docs/targets.md "CAD
// mesh"), ParseCadMesh on the input parsed as JSON. A "mesh_file" resolves
// against the scratch folder, which fuzz_mesh_file's inputs do not share.
#include <nlohmann/json.hpp>

#include "cad_mesh.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json definition =
      nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (definition.is_discarded()) return 0;
  std::string error;
  (void)robocal::ParseCadMesh(definition, robocal::fuzz::ScratchFolder(), &error);
  return 0;
}
