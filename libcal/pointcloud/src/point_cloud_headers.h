// Checks of PCD and PLY headers made before PCL's readers see a file.
//
// PCL's PCDReader and PLYReader trust their headers: fuzzing found
// malformed headers that made them dereference null, allocate terabytes or
// loop for hours (docs/testing.md "Fuzzing"). These checks refuse such a
// header with one line naming the file and the header line.
#pragma once

#include <string>

#include "robocal/status.h"

namespace robocal::pointcloud_internal {

// Only known keywords up to DATA, each at most once; a type and a
// size PCL has a type for per field; non-negative counts; and for binary
// data enough bytes after the header. `bytes` is the whole file.
Status CheckPcdHeader(const std::string& bytes, const std::string& path);

// Whole element counts, a property for every element with rows, and rows
// that fit into the bytes after end_header. `bytes` is the whole file.
Status CheckPlyHeader(const std::string& bytes, const std::string& path);

}  // namespace robocal::pointcloud_internal
