#include "hem/io/timeseries_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hem/io/frf_csv.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace {

using hem::DwellSignals;

using hem::test::contains;
using hem::test::invalid_input_message;

const std::string kTimeseriesHeader = "amplitude_mm,frequency_hz,time_s,displacement_mm,force_n\n";

// Rows of one dwell: `samples` samples at `per_period` points per period, a 200 N/mm spring.
std::string dwell_rows(const std::string& amplitude_mm, double frequency_hz, int samples,
                       int per_period = 32) {
  std::string rows;
  const double amplitude = std::stod(amplitude_mm);
  for (int i = 0; i < samples; ++i) {
    const double time_s = i / (per_period * frequency_hz);
    const double displacement_mm =
        amplitude * std::sin(2 * hem::units::kPi * frequency_hz * time_s);
    rows += amplitude_mm + "," + hem::format_number(frequency_hz) + "," +
            hem::format_number(time_s) + "," + hem::format_number(displacement_mm) + "," +
            hem::format_number(200 * displacement_mm) + "\n";
  }
  return rows;
}

hem::TimeseriesCsv read_timeseries_text(const std::string& text,
                                        hem::TimeseriesCsvReadOptions options = {}) {
  std::istringstream in(text);
  return hem::read_timeseries_csv(in, options);
}

// A valid two-dwell file with `row` put in as line 5 (the header is line 3).
std::string timeseries_with_bad_row(const std::string& row) {
  return std::string("# hem-timeseries v1\n# sample: S1\n") + kTimeseriesHeader + "1,10,0,0,0\n" +
         row + "\n" + dwell_rows("1", 10, 64).substr(11);
}

TEST(TimeseriesCsv, ReadsDwellsInSiUnitsWithMetadata) {
  const std::string text = std::string("# hem-timeseries v1\n# sample: S1\n# preload_n: -500\n") +
                           kTimeseriesHeader + dwell_rows("1.5", 10, 64) +
                           dwell_rows("0.25", 20, 96);
  const auto file = read_timeseries_text(text);
  EXPECT_EQ(file.header.format_line, "hem-timeseries v1");
  EXPECT_EQ(hem::find_metadata(file.header.metadata, "sample"), "S1");
  EXPECT_EQ(hem::find_metadata(file.header.metadata, "preload_n"), "-500");
  ASSERT_EQ(file.dwells.size(), 2u);
  const DwellSignals& first = file.dwells[0];
  EXPECT_EQ(first.amplitude_m, 1.5e-3);
  EXPECT_EQ(first.frequency_hz, 10.0);
  EXPECT_EQ(first.first_line, 5u);
  ASSERT_EQ(first.time_s.size(), 64u);
  ASSERT_EQ(first.displacement_m.size(), 64u);
  ASSERT_EQ(first.force_n.size(), 64u);
  EXPECT_EQ(first.time_s[8], 8 / 320.0);  // the written text is shortest round-trip
  // Sample 8 is a quarter period: x = 1.5 mm, F = 300 N.
  EXPECT_TRUE(hem::test::near_rel(first.displacement_m[8], 1.5e-3, 1e-12));
  EXPECT_TRUE(hem::test::near_rel(first.force_n[8], 300.0, 1e-12));
  const DwellSignals& second = file.dwells[1];
  EXPECT_EQ(second.amplitude_m, 0.25e-3);
  EXPECT_EQ(second.frequency_hz, 20.0);
  EXPECT_EQ(second.first_line, 5u + 64u);
  EXPECT_EQ(second.time_s.size(), 96u);
  EXPECT_TRUE(hem::test::near_rel(second.force_n[8], 50.0, 1e-12));
}

TEST(TimeseriesCsv, CrlfReadsLikeLf) {
  const std::string lf =
      std::string("# hem-timeseries v1\n") + kTimeseriesHeader + dwell_rows("2", 5, 64);
  std::string crlf;
  for (const char c : lf)
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const auto from_lf = read_timeseries_text(lf);
  const auto from_crlf = read_timeseries_text(crlf);
  ASSERT_EQ(from_crlf.dwells.size(), 1u);
  EXPECT_EQ(from_crlf.header.format_line, "hem-timeseries v1");
  EXPECT_EQ(from_crlf.dwells[0].time_s, from_lf.dwells[0].time_s);
  EXPECT_EQ(from_crlf.dwells[0].displacement_m, from_lf.dwells[0].displacement_m);
  EXPECT_EQ(from_crlf.dwells[0].force_n, from_lf.dwells[0].force_n);
}

TEST(TimeseriesCsv, ColumnsInAnyOrderWithExtraColumns) {
  std::string text =
      "# just a comment\nforce_n,note,time_s,frequency_hz,displacement_mm,"
      "amplitude_mm,temperature_c\n";
  for (int i = 0; i < 40; ++i) {
    text += std::to_string(10 * i) + ",x," + hem::format_number(i * 0.05) + ",1,0." +
            std::to_string(i % 10) + ",3,21.5\n";
  }
  const auto file = read_timeseries_text(text);
  ASSERT_EQ(file.dwells.size(), 1u);
  EXPECT_EQ(file.dwells[0].amplitude_m, 3e-3);
  EXPECT_EQ(file.dwells[0].frequency_hz, 1.0);
  EXPECT_EQ(file.dwells[0].force_n[7], 70.0);
  EXPECT_EQ(file.dwells[0].time_s[7], 7 * 0.05);
  EXPECT_EQ(file.dwells[0].displacement_m[7], 0.7e-3);
  EXPECT_EQ(file.header.format_line, "just a comment");
}

TEST(TimeseriesCsv, EqualKeysWrittenDifferentlyAreOneDwell) {
  std::string text = kTimeseriesHeader;
  for (int i = 0; i < 64; ++i) {
    text += std::string(i % 2 ? "1.0" : "1") + "," + (i % 3 ? "10" : "1e1") + "," +
            hem::format_number(i / 320.0) + ",0,0\n";
  }
  EXPECT_EQ(read_timeseries_text(text).dwells.size(), 1u);
}

TEST(TimeseriesCsv, HeaderWithoutRowsHasNoDwells) {
  EXPECT_TRUE(read_timeseries_text(std::string("# hem-timeseries v1\n") + kTimeseriesHeader)
                  .dwells.empty());
}

TEST(TimeseriesCsv, CallbackIsCalledOncePerCompletedDwell) {
  const std::string good = std::string(kTimeseriesHeader) + dwell_rows("1", 10, 64) +
                           dwell_rows("1", 20, 70) + dwell_rows("2", 20, 80);
  std::vector<std::size_t> sizes;
  std::istringstream in(good);
  const auto header = hem::stream_timeseries_csv(
      in, [&](DwellSignals&& dwell) { sizes.push_back(dwell.time_s.size()); });
  EXPECT_EQ(sizes, (std::vector<std::size_t>{64, 70, 80}));
  EXPECT_EQ(header.columns.size(), 5u);

  // The first two dwells reach the callback before the bad row of the third is read.
  std::vector<double> frequencies;
  std::istringstream bad(good + "2,20,9,abc,0\n");
  const auto message = invalid_input_message([&] {
    hem::stream_timeseries_csv(
        bad, [&](DwellSignals&& dwell) { frequencies.push_back(dwell.frequency_hz); });
  });
  EXPECT_EQ(frequencies, (std::vector<double>{10.0, 20.0}));
  EXPECT_TRUE(contains(message, "line 216, column 4 (displacement_mm): 'abc' is not a number"));
}

TEST(TimeseriesCsv, MissingColumn) {
  const auto message = invalid_input_message([] {
    read_timeseries_text("# hem-timeseries v1\namplitude_mm,frequency_hz,time_s,displacement_mm\n");
  });
  EXPECT_TRUE(contains(message, "line 2 (header row): missing column 'force_n'"));
}

TEST(TimeseriesCsv, TextInANumber) {
  const auto message = invalid_input_message(
      [] { read_timeseries_text(timeseries_with_bad_row("1,10,0.003,abc,0")); });
  EXPECT_TRUE(contains(message, "line 5, column 4 (displacement_mm): 'abc' is not a number"));
}

TEST(TimeseriesCsv, NanIsAnError) {
  const auto message = invalid_input_message(
      [] { read_timeseries_text(timeseries_with_bad_row("1,10,0.003,0,NaN")); });
  EXPECT_TRUE(contains(message, "line 5, column 5 (force_n): 'NaN' is not a finite number"));
}

TEST(TimeseriesCsv, InfinityIsAnError) {
  const auto message =
      invalid_input_message([] { read_timeseries_text(timeseries_with_bad_row("1,10,inf,0,0")); });
  EXPECT_TRUE(contains(message, "line 5, column 3 (time_s): 'inf' is not a finite number"));
}

TEST(TimeseriesCsv, NegativeFrequencyIsAnError) {
  const auto message = invalid_input_message(
      [] { read_timeseries_text(timeseries_with_bad_row("1,-10,0.003,0,0")); });
  EXPECT_TRUE(contains(message, "line 5, column 2 (frequency_hz): '-10' is not greater than zero"));
}

TEST(TimeseriesCsv, ZeroAmplitudeIsAnError) {
  const auto message = invalid_input_message(
      [] { read_timeseries_text(timeseries_with_bad_row("0,10,0.003,0,0")); });
  EXPECT_TRUE(contains(message, "line 5, column 1 (amplitude_mm): '0' is not greater than zero"));
}

TEST(TimeseriesCsv, TruncatedLine) {
  const auto message =
      invalid_input_message([] { read_timeseries_text(timeseries_with_bad_row("1,10,0.003")); });
  EXPECT_TRUE(contains(message, "line 5, column 4 (displacement_mm): missing value"));
}

TEST(TimeseriesCsv, FileCutWithinTheLastRowNamesItsLine) {
  // Two dwells on lines 2-65 and 66-145; the cut falls into line 145.
  const std::string text =
      std::string(kTimeseriesHeader) + dwell_rows("1", 10, 64) + dwell_rows("2", 10, 80);
  const std::size_t row_start = text.rfind('\n', text.size() - 2) + 1;
  const std::size_t last_comma = text.rfind(',');
  for (std::size_t cut = row_start + 1; cut <= last_comma + 1; ++cut) {
    const std::string message =
        invalid_input_message([&] { read_timeseries_text(text.substr(0, cut)); });
    EXPECT_TRUE(contains(message, "line 145, column ")) << "cut at byte " << cut;
  }
  // Cut at the line end: a last dwell of 79 samples, still over the two periods it needs.
  const auto at_line_end = read_timeseries_text(text.substr(0, row_start));
  ASSERT_EQ(at_line_end.dwells.size(), 2u);
  EXPECT_EQ(at_line_end.dwells[1].time_s.size(), 79u);
}

TEST(TimeseriesCsv, TrailingBlankLinesAreNotRows) {
  const std::string text = std::string(kTimeseriesHeader) + dwell_rows("1", 10, 64);
  const auto file = read_timeseries_text(text + "\n \r\n\t\n");
  ASSERT_EQ(file.dwells.size(), 1u);
  EXPECT_EQ(file.dwells[0].time_s.size(), 64u);
}

TEST(TimeseriesCsv, BlankAmplitudeIsAnEmptyField) {
  const auto message = invalid_input_message(
      [] { read_timeseries_text(timeseries_with_bad_row(" ,10,0.003,0,0")); });
  EXPECT_TRUE(contains(message, "line 5, column 1 (amplitude_mm): empty field, expected a number"));
}

TEST(TimeseriesCsv, NumbersBeyondADoubleAreOutOfRange) {
  EXPECT_TRUE(contains(invalid_input_message([] {
                         read_timeseries_text(timeseries_with_bad_row("1,10,0.003,0,1e400"));
                       }),
                       "line 5, column 5 (force_n): '1e400' is out of the range of a double"));
  EXPECT_TRUE(contains(invalid_input_message([] {
                         read_timeseries_text(timeseries_with_bad_row("1e400,10,0.003,0,0"));
                       }),
                       "line 5, column 1 (amplitude_mm): '1e400' is out of the range of a double"));
}

TEST(TimeseriesCsv, LatinOneOperatorIsNotUtf8) {
  const std::string text = std::string("# hem-timeseries v1\n# operator: M\xFCller\n") +
                           kTimeseriesHeader + dwell_rows("1", 10, 64);
  EXPECT_EQ(invalid_input_message([&] { read_timeseries_text(text); }),
            "line 2 is not valid UTF-8 (byte 0xFC at offset 13; save it as UTF-8)");
}

TEST(TimeseriesCsv, ExtraField) {
  const auto message = invalid_input_message(
      [] { read_timeseries_text(timeseries_with_bad_row("1,10,0.003,0,0,7")); });
  EXPECT_TRUE(contains(message, "line 5, column 6 (no column): extra field '7'"));
}

TEST(TimeseriesCsv, EmptyFile) {
  const auto message = invalid_input_message([] { read_timeseries_text(""); });
  EXPECT_TRUE(contains(message, "line 1, column 1"));
  EXPECT_TRUE(contains(message, "the input is empty"));
}

TEST(TimeseriesCsv, NoHeader) {
  const auto message =
      invalid_input_message([] { read_timeseries_text("# hem-timeseries v1\n\n"); });
  EXPECT_TRUE(contains(message, "line 3, column 1 (): no header row"));
}

TEST(TimeseriesCsv, TimeGoingBackIsAnError) {
  const auto message =
      invalid_input_message([] { read_timeseries_text(timeseries_with_bad_row("1,10,-0.5,0,0")); });
  EXPECT_TRUE(contains(message, "line 5, column 3 (time_s): time -0.5 s is not after"));
}

TEST(TimeseriesCsv, RepeatedTimeIsAnError) {
  const auto message =
      invalid_input_message([] { read_timeseries_text(timeseries_with_bad_row("1,10,0,0,0")); });
  EXPECT_TRUE(contains(message, "line 5, column 3 (time_s): time 0 s is not after"));
}

TEST(TimeseriesCsv, DwellOfFewerThanTwoPeriodsIsAnError) {
  // 40 samples at 32 per period span 1.25 periods; the dwell is on lines 3-42.
  const std::string text = std::string("# hem-timeseries v1\n") + kTimeseriesHeader +
                           dwell_rows("1", 10, 40) + dwell_rows("1", 20, 64);
  const auto message = invalid_input_message([&] { read_timeseries_text(text); });
  EXPECT_TRUE(contains(message,
                       "line 42, column 3 (time_s): the dwell of lines 3-42 (1 mm, 10 Hz) "
                       "spans 1.25 periods; at least 2 are needed"));
  // A last dwell of a single row spans no period.
  const auto single = invalid_input_message([&] {
    read_timeseries_text(std::string(kTimeseriesHeader) + dwell_rows("1", 10, 64) + "2,10,0,0,0\n");
  });
  EXPECT_TRUE(contains(single, "line 66, column 3 (time_s): the dwell of lines 66-66"));
}

TEST(TimeseriesCsv, ExactlyTwoPeriodsAreEnough) {
  EXPECT_EQ(
      read_timeseries_text(std::string(kTimeseriesHeader) + dwell_rows("1", 7, 64)).dwells.size(),
      1u);
  EXPECT_EQ(
      read_timeseries_text(std::string(kTimeseriesHeader) + dwell_rows("1", 7, 2, 1)).dwells.size(),
      1u);
  EXPECT_TRUE(contains(invalid_input_message([] {
                         read_timeseries_text(std::string(kTimeseriesHeader) +
                                              dwell_rows("1", 7, 63));
                       }),
                       "spans 1.969 periods"));
}

TEST(TimeseriesCsv, SizeLimit) {
  const std::string text = std::string(kTimeseriesHeader) + dwell_rows("1", 10, 64);
  EXPECT_EQ(read_timeseries_text(text, {.csv = {.max_bytes = text.size()}}).dwells.size(), 1u);
  const auto message =
      invalid_input_message([&] { read_timeseries_text(text, {.csv = {.max_bytes = 200}}); });
  EXPECT_TRUE(contains(message, "the input is larger than the limit of 200 bytes"));
  // The 201st byte is on the line after the 200 bytes' last line ending.
  const std::string kept = text.substr(0, 200);
  const auto line = std::count(kept.begin(), kept.end(), '\n') + 1;
  const auto column =
      std::count(kept.begin() + static_cast<long>(kept.rfind('\n')), kept.end(), ',') + 1;
  EXPECT_EQ(line, 5);
  EXPECT_TRUE(contains(
      message, "line " + std::to_string(line) + ", column " + std::to_string(column) + " ("));
}

// Doubles of every magnitude and awkward digits, signed zero and subnormals among them.
std::vector<double> awkward_timeseries_doubles(std::size_t count, std::uint64_t seed) {
  return hem::test::awkward_doubles(count, seed,
                                    {0.1 + 0.2, 1e-7, -0.0, 5e-324, 1.7976931348623157e308 * 1e-3,
                                     2.2250738585072014e-308, 123456789.123456789});
}

TEST(TimeseriesCsv, WriteThenReadRoundTripsEveryDoubleExactly) {
  const auto values = awkward_timeseries_doubles(3000, 7);
  std::vector<DwellSignals> dwells(3);
  double time_s = -1e6;
  for (std::size_t d = 0; d < dwells.size(); ++d) {
    dwells[d].amplitude_m = std::abs(values[d + 10]);
    dwells[d].frequency_hz = 1e-3 + static_cast<double>(d) / 3.0;
    for (std::size_t i = 0; i < 900; ++i) {
      time_s = std::nextafter(time_s + 0.1 * static_cast<double>(i % 7), 1e300);
      dwells[d].time_s.push_back(time_s);
      dwells[d].displacement_m.push_back(values[(d * 900 + i) % values.size()]);
      dwells[d].force_n.push_back(values[(d * 900 + i + 1234) % values.size()]);
    }
  }
  dwells[0].frequency_hz = 1e6;  // spans periods enough at any sampling
  dwells[1].frequency_hz = 3e5;
  dwells[2].frequency_hz = 1.0 / 3.0 * 1e5;
  std::ostringstream out;
  hem::write_timeseries_csv(out, dwells, {.metadata = {{"sample", "S1"}, {"seed", "7"}}});
  const std::string text = out.str();
  EXPECT_TRUE(
      text.starts_with("# hem-timeseries v1\n# sample: S1\n# seed: 7\n"
                       "amplitude_mm,frequency_hz,time_s,displacement_mm,force_n\n"));
  const auto file = read_timeseries_text(text);
  EXPECT_EQ(file.header.metadata, (hem::CsvMetadata{{"sample", "S1"}, {"seed", "7"}}));
  ASSERT_EQ(file.dwells.size(), dwells.size());
  for (std::size_t d = 0; d < dwells.size(); ++d) {
    EXPECT_EQ(file.dwells[d].amplitude_m, dwells[d].amplitude_m);
    EXPECT_EQ(file.dwells[d].frequency_hz, dwells[d].frequency_hz);
    EXPECT_EQ(file.dwells[d].time_s, dwells[d].time_s);
    EXPECT_EQ(file.dwells[d].displacement_m, dwells[d].displacement_m);
    EXPECT_EQ(file.dwells[d].force_n, dwells[d].force_n);
  }
}

TEST(TimeseriesCsv, WriterUsesMillimetres) {
  DwellSignals dwell{.amplitude_m = 1.5e-3,
                     .frequency_hz = 10,
                     .time_s = {0, 0.1, 0.2},
                     .displacement_m = {0, 1e-3, -2.5e-4},
                     .force_n = {0, 200, -50},
                     .first_line = 0};
  std::ostringstream out;
  hem::write_timeseries_csv_dwell(out, dwell);
  EXPECT_EQ(out.str(), "1.5,10,0,0,0\n1.5,10,0.1,1,200\n1.5,10,0.2,-0.25,-50\n");
}

TEST(TimeseriesCsv, WriterRefusesDwellsAReaderWouldJoin) {
  std::vector<DwellSignals> dwells(2);
  for (auto& dwell : dwells) {
    dwell.amplitude_m = 1e-3;
    dwell.frequency_hz = 10;
  }
  std::ostringstream out;
  EXPECT_TRUE(contains(invalid_input_message([&] { hem::write_timeseries_csv(out, dwells); }),
                       "dwells 1 and 2 have the same amplitude and frequency"));
}

TEST(TimeseriesCsv, WriterRefusesSignalsOfDifferentLengths) {
  DwellSignals dwell{.amplitude_m = 1e-3,
                     .frequency_hz = 10,
                     .time_s = {0, 1},
                     .displacement_m = {0},
                     .force_n = {0, 1},
                     .first_line = 0};
  std::ostringstream out;
  EXPECT_TRUE(contains(invalid_input_message([&] { hem::write_timeseries_csv_dwell(out, dwell); }),
                       "has 2 times, 1 displacements and 2 forces"));
}

}  // namespace
