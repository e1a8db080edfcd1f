// The packed times of a dwell (time_codec.hpp): exact for any times, about a byte a sample for
// a uniform clock, and a damaged record is an error, not wrong numbers.

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "db_test_data.hpp"
#include "hem_db/error.hpp"
#include "hem_db/time_codec.hpp"

using hem::db::pack_times;
using hem::db::unpack_times;
using hem::db::test::same_bits;

namespace {

std::vector<double> round_trip(const std::vector<double>& times) {
  return unpack_times(pack_times(times), times.size());
}

}  // namespace

TEST(TimeCodec, TheVirtualRigsClockPacksToAboutAByteASample) {
  // periodic_response.hpp's times: every 4th integrator step of a 1/(f * 512) step.
  const double step = (1.0 / 19.2) / 512;
  std::vector<double> times;
  for (int i = 0; i < 1024; ++i)
    times.push_back(static_cast<double>(4 * i) * step);
  const auto packed = pack_times(times);
  EXPECT_TRUE(same_bits(unpack_times(packed, times.size()), times));
  // 10 binades from 0 up cost a long varint each; within one the step changes by an ulp.
  EXPECT_LT(static_cast<double>(packed.size()) / static_cast<double>(times.size()), 1.2);
}

TEST(TimeCodec, AnOffsetClockAndADecimalClockArePackedExactly) {
  std::vector<double> offset, decimal;
  for (int i = 0; i < 2000; ++i) {
    offset.push_back(1234.5678 + i * (1.0 / 5120));
    decimal.push_back(std::stod(std::to_string(i * 0.0001953)));  // printed with 6 decimals
  }
  EXPECT_TRUE(same_bits(round_trip(offset), offset));
  EXPECT_TRUE(same_bits(round_trip(decimal), decimal));
  EXPECT_LT(pack_times(offset).size(), 2 * offset.size());
}

TEST(TimeCodec, AnyBitPatternComesBackExactly) {
  std::mt19937_64 random(7);
  std::vector<double> times{0.0,
                            -0.0,
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::max(),
                            1e300,
                            -1e-300,
                            std::numeric_limits<double>::infinity()};
  for (int i = 0; i < 500; ++i)
    times.push_back(std::bit_cast<double>(random()));  // NaNs and all
  const auto back = round_trip(times);
  EXPECT_TRUE(same_bits(back, times));
  EXPECT_TRUE(round_trip({}).empty());
}

TEST(TimeCodec, ADamagedRecordIsRefused) {
  const std::vector<double> times{0.0, 0.001, 0.002, 0.003};
  auto packed = pack_times(times);
  EXPECT_THROW(unpack_times(packed, times.size() + 1), hem::db::DatabaseError);  // ends early
  EXPECT_THROW(unpack_times(packed, times.size() - 1), hem::db::DatabaseError);  // left over
  const std::vector<std::byte> endless(11, std::byte{0xff});
  EXPECT_THROW(unpack_times(endless, 1), hem::db::DatabaseError);  // varint past 64 bits
}
