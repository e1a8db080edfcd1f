#include "hem_db/time_codec.hpp"

#include <bit>
#include <cstdint>

#include "hem_db/error.hpp"

namespace hem::db {
namespace {

// Unsigned arithmetic throughout: the differences wrap modulo 2^64 (well defined) and undo
// exactly; the zigzag code makes small negative differences small varints too.
std::uint64_t zigzag(std::uint64_t x) {
  return (x << 1) ^ (std::uint64_t{0} - (x >> 63));
}
std::uint64_t unzigzag(std::uint64_t z) {
  return (z >> 1) ^ (std::uint64_t{0} - (z & 1));
}

void put_varint(std::vector<std::byte>& out, std::uint64_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<std::byte>((value & 0x7f) | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<std::byte>(value));
}

[[noreturn]] void damaged(const char* what) {
  throw DatabaseError(std::string("a dwell's packed times are damaged: ") + what, 0);
}

}  // namespace

std::vector<std::byte> pack_times(std::span<const double> time_s) {
  std::vector<std::byte> out;
  out.reserve(time_s.size() + 32);
  std::uint64_t previous = 0, previous_step = 0;
  for (const double t : time_s) {
    const auto bits = std::bit_cast<std::uint64_t>(t);
    const std::uint64_t step = bits - previous;
    put_varint(out, zigzag(step - previous_step));
    previous = bits;
    previous_step = step;
  }
  return out;
}

std::vector<double> unpack_times(std::span<const std::byte> packed, std::size_t count) {
  std::vector<double> time_s;
  time_s.reserve(count);
  std::uint64_t previous = 0, previous_step = 0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint64_t z = 0;
    for (int shift = 0;; shift += 7) {
      if (at == packed.size()) damaged("it ends early");
      if (shift > 63) damaged("a varint runs past 64 bits");
      const auto byte = std::to_integer<std::uint64_t>(packed[at++]);
      z |= (byte & 0x7f) << shift;
      if (!(byte & 0x80)) break;
    }
    previous_step += unzigzag(z);
    previous += previous_step;
    time_s.push_back(std::bit_cast<double>(previous));
  }
  if (at != packed.size()) damaged("bytes are left over");
  return time_s;
}

}  // namespace hem::db
