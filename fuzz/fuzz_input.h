// The fuzz targets' view of an input (docs/testing.md "Fuzzing"): the readers
// under test open files by path, so each input is written to a file in a
// scratch folder of the process first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace robocal::fuzz {

// The folder the inputs are written to: made on first use (mkdtemp under
// $TMPDIR or /tmp), removed with its contents when the process exits.
const std::string& ScratchFolder();

// Writes the bytes to ScratchFolder()/file_name (replacing an earlier input)
// and returns the path. Aborts when the file cannot be written: that is the
// harness failing, not the reader.
std::string WriteInput(const std::string& file_name, const std::uint8_t* data, std::size_t size);

// The input as text (the bytes as they are, NULs included).
inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace robocal::fuzz

// The libFuzzer entry point every target defines; replay_main.cc calls it
// for the corpus when the target is built without libFuzzer.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
