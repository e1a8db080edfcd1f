#pragma once
// The times of a dwell, packed without loss: a rig samples uniformly, so the IEEE-754 bit
// patterns of its times step by a nearly constant amount within each binade. Stored as the
// second difference of the bit patterns (integer arithmetic only, so the same on every host and
// compiler), each zigzag-coded as a varint: 1 byte a sample for a uniform clock, against 8 for
// the float64 itself, and exact for any times at all (an irregular clock only packs worse).
// The Gorilla time-series format (Pelkonen et al., VLDB 2015) packs its timestamps the same way.

#include <cstddef>
#include <span>
#include <vector>

namespace hem::db {

std::vector<std::byte> pack_times(std::span<const double> time_s);
// The `count` times of a packed record; throws DatabaseError if the record is damaged (ends
// early, has bytes left over, or a varint runs past 64 bits).
std::vector<double> unpack_times(std::span<const std::byte> packed, std::size_t count);

}  // namespace hem::db
