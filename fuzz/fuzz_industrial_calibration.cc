// Fuzz target: the ROS-Industrial industrial_calibration importer
// (docs/interop.md "Import: industrial_calibration"),
// ImportIndustrialCalibration on the input as cal_data.yaml. The scratch
// folder holds one valid pose file, poses/0.yaml (the identity), and one
// image, images/0.png (tests/data/circles/blank_320x240.png), for the input
// to refer to; nothing is written.
#include <filesystem>

#include "fuzz_input.h"
#include "robocal/industrial_calibration_import.h"

namespace {

void WriteReferencedFiles() {
  namespace fs = std::filesystem;
  const fs::path scratch = robocal::fuzz::ScratchFolder();
  fs::create_directories(scratch / "poses");
  fs::create_directories(scratch / "images");
  const std::string pose = "x: 0\ny: 0\nz: 0.5\nqx: 0\nqy: 0\nqz: 0\nqw: 1\n";
  robocal::fuzz::WriteInput("poses/0.yaml", reinterpret_cast<const std::uint8_t*>(pose.data()),
                            pose.size());
  fs::copy_file(ROBOCAL_FUZZ_TEST_DATA_DIR "/circles/blank_320x240.png", scratch / "images/0.png",
                fs::copy_options::overwrite_existing);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool prepared = (WriteReferencedFiles(), true);
  (void)prepared;
  const std::string path = robocal::fuzz::WriteInput("cal_data.yaml", data, size);
  robocal::IndustrialCalibrationImportOptions options;
  options.dataset_path = robocal::fuzz::ScratchFolder() + "/out/dataset.json";
  options.target_path = robocal::fuzz::ScratchFolder() + "/out/target.json";
  (void)robocal::ImportIndustrialCalibration(path, options);
  return 0;
}
