// Fuzz target: the dataset loader (docs/dataset-format.md), LoadDataset on a
// file dataset.json holding the input. Robots named by the input resolve in
// share/robots; every referenced file lies in the scratch folder (or not).
#include "fuzz_input.h"
#include "robocal/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = robocal::fuzz::WriteInput("dataset.json", data, size);
  (void)robocal::LoadDataset(path);
  return 0;
}
