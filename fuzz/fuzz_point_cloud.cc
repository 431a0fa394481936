// Fuzz target: point cloud files (docs/dataset-format.md "Point clouds"),
// ReadPointCloud on the input as cloud.ply or cloud.pcd. The first byte picks
// the format (even: PLY, odd: PCD); the rest is the file. PCL itself crashes
// on some malformed PCD files, which is why point_cloud_io.cc checks the
// headers first: this target tests that check.
#include "fuzz_input.h"
#include "robocal/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char* name = data[0] % 2 == 0 ? "cloud.ply" : "cloud.pcd";
  const std::string path = robocal::fuzz::WriteInput(name, data + 1, size - 1);
  (void)robocal::ReadPointCloud(path);
  return 0;
}
