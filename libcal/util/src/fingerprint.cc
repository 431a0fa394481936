#include "robocal/fingerprint.h"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace robocal {
namespace {

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;
constexpr std::uint64_t kFnvPrime = 0x100000001b3ULL;

void Mix(const unsigned char* bytes, size_t size, std::uint64_t* hash) {
  for (size_t k = 0; k < size; ++k) {
    *hash ^= bytes[k];
    *hash *= kFnvPrime;
  }
}

void MixSize(std::uint64_t size, std::uint64_t* hash) {
  unsigned char size_bytes[8];
  for (int k = 0; k < 8; ++k) size_bytes[k] = static_cast<unsigned char>(size >> (8 * k));
  Mix(size_bytes, sizeof(size_bytes), hash);
}

std::string FingerprintText(std::uint64_t hash) {
  char text[32];
  std::snprintf(text, sizeof(text), "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace

StatusOr<std::string> FingerprintOfFiles(const std::vector<std::string>& files) {
  std::uint64_t hash = kFnvOffset;
  std::vector<char> buffer(1 << 16);
  for (const std::string& file : files) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return Status::Error(file + ": cannot read for the fingerprint: " + std::strerror(errno));
    in.seekg(0, std::ios::end);
    const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
    in.seekg(0, std::ios::beg);
    MixSize(size, &hash);
    while (in) {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      Mix(reinterpret_cast<const unsigned char*>(buffer.data()), static_cast<size_t>(in.gcount()),
          &hash);
    }
    if (in.bad()) return Status::Error(file + ": read error while computing the fingerprint");
  }
  return FingerprintText(hash);
}

std::string FingerprintOfContents(const std::vector<std::string>& contents) {
  std::uint64_t hash = kFnvOffset;
  for (const std::string& content : contents) {
    MixSize(content.size(), &hash);
    Mix(reinterpret_cast<const unsigned char*>(content.data()), content.size(), &hash);
  }
  return FingerprintText(hash);
}

}  // namespace robocal
