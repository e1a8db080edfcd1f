// Signals as little-endian float64 BLOBs: exact, and the documented byte layout.

#include "hem_db/signal_blob.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hem_db/error.hpp"

namespace {

TEST(SignalBlob, RoundTripIsBitExact) {
  const std::vector<double> values{0.1,
                                   -0.0,
                                   1.0 / 3.0,
                                   std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::max(),
                                   -std::numeric_limits<double>::infinity(),
                                   std::nextafter(1.0, 2.0)};
  const auto bytes = hem::db::encode_float64_le(values);
  ASSERT_EQ(bytes.size(), 8 * values.size());
  const auto decoded = hem::db::decode_float64_le(bytes);
  ASSERT_EQ(decoded.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(std::signbit(decoded[i]), std::signbit(values[i])) << i;
    EXPECT_EQ(decoded[i], values[i]) << i;
  }
}

TEST(SignalBlob, LayoutIsLittleEndianFloat64) {
  // 1.0 = 0x3FF0000000000000: the most significant byte last.
  const std::vector<double> one{1.0};
  const auto bytes = hem::db::encode_float64_le(one);
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_EQ(bytes[i], std::byte{0}) << i;
  EXPECT_EQ(bytes[6], std::byte{0xf0});
  EXPECT_EQ(bytes[7], std::byte{0x3f});
}

TEST(SignalBlob, EmptyAndDamaged) {
  EXPECT_TRUE(hem::db::decode_float64_le({}).empty());
  const std::vector<std::byte> seven(7);
  EXPECT_THROW(hem::db::decode_float64_le(seven), hem::db::DatabaseError);
}

}  // namespace
