#include "fuzz_input.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

namespace robocal::fuzz {
namespace {

void RemoveScratchFolder() {
  std::error_code ignored;
  std::filesystem::remove_all(ScratchFolder(), ignored);
}

std::string MakeScratchFolder() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/robocal_fuzz.XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (mkdtemp(buffer.data()) == nullptr) {
    std::perror("robocal fuzz: mkdtemp");
    std::abort();
  }
  return std::string(buffer.data());
}

}  // namespace

const std::string& ScratchFolder() {
  // Never destroyed: RemoveScratchFolder runs at exit, after the destructors
  // of function-local statics made after its registration (ASan found the
  // use after free of a plain static string here).
  static const std::string* const folder = [] {
    const std::string* made = new std::string(MakeScratchFolder());
    std::atexit(RemoveScratchFolder);
    return made;
  }();
  return *folder;
}

std::string WriteInput(const std::string& file_name, const std::uint8_t* data, std::size_t size) {
  const std::string path = ScratchFolder() + "/" + file_name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "robocal fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

}  // namespace robocal::fuzz
