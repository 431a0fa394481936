// Fingerprints of input files, so that an output can name the inputs it
// belongs to (result.json and truth.json carry the fingerprint of their
// dataset; docs/cli.md "Fingerprints").
//
//   h = FNV-1a 64 over, for each file in order, its size (8 bytes, little
//       endian) followed by its bytes
//
// Not a cryptographic hash: it tells a result of another dataset (or of an
// edited one) from the right one, not a forgery.
#pragma once

#include <string>
#include <vector>

#include "robocal/status.h"

namespace robocal {

// "fnv1a64:<16 hex digits>" of the contents of `files` (names do not enter);
// an unreadable file is an error naming it.
StatusOr<std::string> FingerprintOfFiles(const std::vector<std::string>& files);

// The same of contents held in memory (files about to be written): equal to
// FingerprintOfFiles of files holding `contents`.
std::string FingerprintOfContents(const std::vector<std::string>& contents);

}  // namespace robocal
