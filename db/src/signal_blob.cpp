#include "hem_db/signal_blob.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "hem_db/error.hpp"

namespace hem::db {
namespace {

// Byte order of the stored form is little-endian whatever the host's.
std::uint64_t to_little_endian(std::uint64_t bits) {
  if constexpr (std::endian::native == std::endian::little) {
    return bits;
  } else {
    std::uint64_t swapped = 0;
    for (int i = 0; i < 8; ++i)
      swapped |= ((bits >> (8 * i)) & 0xff) << (56 - 8 * i);
    return swapped;
  }
}

}  // namespace

std::vector<std::byte> encode_float64_le(std::span<const double> values) {
  std::vector<std::byte> bytes(8 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::uint64_t bits = to_little_endian(std::bit_cast<std::uint64_t>(values[i]));
    std::memcpy(bytes.data() + 8 * i, &bits, 8);
  }
  return bytes;
}

std::vector<double> decode_float64_le(std::span<const std::byte> bytes) {
  if (bytes.size() % 8 != 0)
    throw DatabaseError("stored signal of " + std::to_string(bytes.size()) +
                            " bytes is not a whole number of float64 values",
                        0);
  std::vector<double> values(bytes.size() / 8);
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, bytes.data() + 8 * i, 8);
    values[i] = std::bit_cast<double>(to_little_endian(bits));
  }
  return values;
}

}  // namespace hem::db
