// Fuzz target: CAD mesh files (docs/targets.md "CAD mesh"), ReadMeshFile on
// the input as mesh.stl, mesh.obj or mesh.ply: the first byte picks the
// format (modulo 3: STL, OBJ, PLY), the rest is the file, read in metres.
#include "fuzz_input.h"
#include "mesh_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kNames[] = {"mesh.stl", "mesh.obj", "mesh.ply"};
  const std::string path = robocal::fuzz::WriteInput(kNames[data[0] % 3], data + 1, size - 1);
  std::string error;
  (void)robocal::ReadMeshFile(path, 1.0, &error);
  return 0;
}
