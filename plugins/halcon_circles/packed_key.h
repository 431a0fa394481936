// One 64-bit hash key from two 32-bit integers (a cell or a lattice index).
#pragma once

namespace robocal::circles {

// `high` in the upper, `low` in the lower 32 bits. In unsigned arithmetic:
// shifting a negative number left is undefined behaviour (UBSan found it).
inline long long PackedKey(int high, int low) {
  return static_cast<long long>((static_cast<unsigned long long>(static_cast<unsigned>(high)) << 32) |
                                static_cast<unsigned>(low));
}

}  // namespace robocal::circles
