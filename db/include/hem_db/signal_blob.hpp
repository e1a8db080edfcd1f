#pragma once
// Time signals as compact BLOBs: little-endian IEEE-754 float64, 8 bytes a sample, on every host.
// float64, not float32, so that the stored signals are the file's values bit for bit and `hem
// frf` on them gives what it gives on the file.

#include <cstddef>
#include <span>
#include <vector>

namespace hem::db {

std::vector<std::byte> encode_float64_le(std::span<const double> values);
// Throws DatabaseError if the size is not a multiple of 8 (a damaged record).
std::vector<double> decode_float64_le(std::span<const std::byte> bytes);

}  // namespace hem::db
