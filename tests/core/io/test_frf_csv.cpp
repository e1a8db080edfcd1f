#include "hem/io/frf_csv.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hem/io/csv_reader.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace {

using hem::FrfPoint;

using hem::test::contains;
using hem::test::invalid_input_message;

hem::FrfCsv read_frf_text(const std::string& text, const hem::FrfCsvReadOptions& options = {}) {
  std::istringstream in(text);
  return hem::read_frf_csv(in, options);
}

const std::string kFrfHeader = "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n";

// A valid file whose line 4 is `row` (line 3 is a good row).
std::string frf_with_bad_row(const std::string& row) {
  return std::string(kFrfHeader) + "1,10,200,30\n" + row + "\n1,30,220,50\n";
}

TEST(FrfCsv, ReadsInPhaseAndQuadratureStiffness) {
  const auto file = read_frf_text(
      "# hem-frf v1\n# sample: S1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n"
      "1,10,217.84,30.5\r\n0.5,12.5,-12,0\r\n");
  EXPECT_EQ(hem::find_metadata(file.header.metadata, "sample"), "S1");
  ASSERT_EQ(file.points.size(), 2u);
  EXPECT_EQ(file.points[0].amplitude_m, 1e-3);
  EXPECT_EQ(file.points[0].frequency_hz, 10.0);
  EXPECT_EQ(file.points[0].stiffness_n_per_m, std::complex<double>(217840.0, 30500.0));
  EXPECT_FALSE(file.points[0].thd);
  EXPECT_FALSE(file.points[0].n_periods);
  EXPECT_FALSE(file.points[0].k_uncertainty_n_per_m);
  EXPECT_EQ(file.points[1].amplitude_m, 0.5e-3);
  EXPECT_EQ(file.points[1].stiffness_n_per_m, std::complex<double>(-12000.0, 0.0));
}

TEST(FrfCsv, ReadsModulusAndLossAngle) {
  const auto file = read_frf_text(
      "# hem-frf v1\nloss_angle_deg,frequency_hz,modulus_n_per_mm,amplitude_mm,comment\n"
      "30,10,200,1,a\n90,15,100,1,b\n");
  ASSERT_EQ(file.points.size(), 2u);
  const auto expected = std::polar(200e3, hem::units::kPi / 6);
  EXPECT_TRUE(hem::test::near_rel(file.points[0].stiffness_n_per_m, expected, 1e-14));
  EXPECT_TRUE(
      hem::test::near_rel(file.points[0].stiffness_n_per_m.real(), 173205.08075688772, 1e-14));
  EXPECT_TRUE(hem::test::near_rel(file.points[1].stiffness_n_per_m.imag(), 100e3, 1e-14));
  EXPECT_LT(std::abs(file.points[1].stiffness_n_per_m.real()), 1e-10 * 100e3);
}

TEST(FrfCsv, PrefersInPhaseAndQuadratureWhenBothFormsAreGiven) {
  const auto file = read_frf_text(
      "amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm,modulus_n_per_mm,loss_angle_deg\n"
      "1,10,0.1,0.2,999,45\n");
  ASSERT_EQ(file.points.size(), 1u);
  EXPECT_EQ(file.points[0].stiffness_n_per_m, std::complex<double>(100.0, 200.0));
}

TEST(FrfCsv, ReadsOptionalQualityColumnsAndRequestedExtras) {
  const auto file = read_frf_text(
      "# hem-frf v1\n"
      "n_periods,thd,amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm,k_uncertainty_n_per_mm,"
      "k2_uncertainty_n_per_mm,temperature_c\n"
      "32,0.015,1,10,200,30,0.25,0.5,21.5\n",
      {.csv = {}, .extra_columns = {"temperature_c"}});
  ASSERT_EQ(file.points.size(), 1u);
  const FrfPoint& point = file.points[0];
  EXPECT_EQ(point.n_periods, 32.0);
  EXPECT_EQ(point.thd, 0.015);
  EXPECT_EQ(point.k_uncertainty_n_per_m, 250.0);
  EXPECT_EQ(point.k2_uncertainty_n_per_m, 500.0);
  ASSERT_EQ(point.extra.count("temperature_c"), 1u);
  EXPECT_EQ(point.extra.at("temperature_c"), 21.5);
}

TEST(FrfCsv, RequestedExtraColumnMustBeThere) {
  const auto message = invalid_input_message([] {
    read_frf_text(std::string(kFrfHeader) + "1,10,1,1\n", {.csv = {}, .extra_columns = {"x"}});
  });
  EXPECT_TRUE(contains(message, "line 2 (header row): missing column 'x'"));
}

TEST(FrfCsv, MissingAmplitudeColumn) {
  const auto message = invalid_input_message(
      [] { read_frf_text("# hem-frf v1\nfrequency_hz,k_n_per_mm,k2_n_per_mm\n"); });
  EXPECT_TRUE(contains(message, "line 2 (header row): missing column 'amplitude_mm'"));
}

TEST(FrfCsv, MissingQuadratureColumnNamesBothForms) {
  const auto message = invalid_input_message([] {
    read_frf_text("# hem-frf v1\n# a: b\namplitude_mm,frequency_hz,k_n_per_mm\n1,10,2\n");
  });
  EXPECT_TRUE(contains(message, "line 3 (header row): missing column 'k2_n_per_mm'"));
  EXPECT_TRUE(contains(message, "modulus_n_per_mm and loss_angle_deg"));
  const auto polar = invalid_input_message(
      [] { read_frf_text("amplitude_mm,frequency_hz,modulus_n_per_mm\n1,10,2\n"); });
  EXPECT_TRUE(contains(polar, "line 1 (header row): missing column 'loss_angle_deg'"));
}

TEST(FrfCsv, TextInANumber) {
  const auto message =
      invalid_input_message([] { read_frf_text(frf_with_bad_row("1,20,2x0,30")); });
  EXPECT_TRUE(contains(message, "line 4, column 3 (k_n_per_mm): '2x0' is not a number"));
}

TEST(FrfCsv, NanIsAnError) {
  const auto message =
      invalid_input_message([] { read_frf_text(frf_with_bad_row("1,20,200,nan")); });
  EXPECT_TRUE(contains(message, "line 4, column 4 (k2_n_per_mm): 'nan' is not a finite number"));
}

TEST(FrfCsv, InfinityIsAnError) {
  const auto message =
      invalid_input_message([] { read_frf_text(frf_with_bad_row("1,inf,200,30")); });
  EXPECT_TRUE(contains(message, "line 4, column 2 (frequency_hz): 'inf' is not a finite number"));
}

TEST(FrfCsv, ZeroFrequencyIsAnError) {
  const auto message = invalid_input_message([] { read_frf_text(frf_with_bad_row("1,0,200,30")); });
  EXPECT_TRUE(contains(message, "line 4, column 2 (frequency_hz): '0' is not greater than zero"));
}

TEST(FrfCsv, NegativeAmplitudeIsAnError) {
  const auto message =
      invalid_input_message([] { read_frf_text(frf_with_bad_row("-1,20,200,30")); });
  EXPECT_TRUE(contains(message, "line 4, column 1 (amplitude_mm): '-1' is not greater than zero"));
}

TEST(FrfCsv, FewerThanTwoPeriodsIsAnError) {
  const auto message = invalid_input_message([] {
    read_frf_text(
        "amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm,n_periods\n1,10,1,1,2\n"
        "1,20,1,1,1.5\n");
  });
  EXPECT_TRUE(contains(message, "line 3, column 5 (n_periods): '1.5' periods"));
}

TEST(FrfCsv, NegativeThdUncertaintyOrModulusIsAnError) {
  EXPECT_TRUE(contains(invalid_input_message([] {
                         read_frf_text(
                             "amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm,thd\n"
                             "1,10,1,1,-0.1\n");
                       }),
                       "line 2, column 5 (thd): '-0.1' is negative"));
  EXPECT_TRUE(contains(invalid_input_message([] {
                         read_frf_text(
                             "k_uncertainty_n_per_mm,amplitude_mm,frequency_hz,k_n_per_mm,"
                             "k2_n_per_mm\n-2,1,10,1,1\n");
                       }),
                       "line 2, column 1 (k_uncertainty_n_per_mm): '-2' is negative"));
  EXPECT_TRUE(contains(invalid_input_message([] {
                         read_frf_text(
                             "amplitude_mm,frequency_hz,modulus_n_per_mm,loss_angle_deg\n"
                             "1,10,-5,3\n");
                       }),
                       "line 2, column 3 (modulus_n_per_mm): '-5' is negative"));
}

TEST(FrfCsv, TruncatedLine) {
  const auto message = invalid_input_message([] { read_frf_text(frf_with_bad_row("1,20")); });
  EXPECT_TRUE(contains(message, "line 4, column 3 (k_n_per_mm): missing value"));
}

TEST(FrfCsv, BlankAndHugeNumbersNameLineAndColumn) {
  const std::string header = "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n";
  EXPECT_TRUE(contains(invalid_input_message([&] { read_frf_text(header + "\t,10,200,30\n"); }),
                       "line 3, column 1 (amplitude_mm): empty field, expected a number"));
  EXPECT_TRUE(contains(invalid_input_message([&] { read_frf_text(header + "1,10,1e400,30\n"); }),
                       "line 3, column 3 (k_n_per_mm): '1e400' is out of the range of a double"));
  // 1e306 N/mm is finite, 1e309 N/m is not: the range is that of the SI value.
  EXPECT_TRUE(contains(invalid_input_message([&] { read_frf_text(header + "1,10,200,1e306\n"); }),
                       "line 3, column 4 (k2_n_per_mm): '1e306' is out of the range of a double"));
}

TEST(FrfCsv, FileCutWithinTheLastRowNamesItsLine) {
  const std::string text =
      "amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n1,10,200,30\n1,20,210,35\n";
  for (const std::size_t cut : {text.size() - 11, text.size() - 9, text.size() - 4}) {
    EXPECT_TRUE(contains(invalid_input_message([&] { read_frf_text(text.substr(0, cut)); }),
                         "line 3, column "))
        << text.substr(0, cut);
  }
}

TEST(FrfCsv, InvalidUtf8InAnIgnoredColumnIsRefused) {
  const auto message = invalid_input_message([] {
    read_frf_text("amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm,note\n1,10,200,30,\xE9t\xE9\n");
  });
  EXPECT_TRUE(contains(message, "line 2 is not valid UTF-8 (byte 0xE9 at offset 12"));
}

TEST(FrfCsv, ExtraField) {
  const auto message = invalid_input_message([] { read_frf_text(frf_with_bad_row("1,20,1,2,3")); });
  EXPECT_TRUE(contains(message, "line 4, column 5 (no column): extra field '3'"));
}

TEST(FrfCsv, EmptyFile) {
  const auto message = invalid_input_message([] { read_frf_text(""); });
  EXPECT_TRUE(contains(message, "line 1, column 1 (): the input is empty"));
}

TEST(FrfCsv, SizeLimit) {
  const std::string text =
      frf_with_bad_row("1,20,210,40");  // 98 bytes; line 5 starts after byte 86
  EXPECT_EQ(
      read_frf_text(text, {.csv = {.max_bytes = text.size()}, .extra_columns = {}}).points.size(),
      3u);
  const auto message = invalid_input_message(
      [&] { read_frf_text(text, {.csv = {.max_bytes = 88}, .extra_columns = {}}); });
  EXPECT_TRUE(contains(message,
                       "line 5, column 2 (frequency_hz): the input is larger than the "
                       "limit of 88 bytes"));
}

TEST(FormatNumberScaled, ShiftsTheShortestDigits) {
  EXPECT_EQ(hem::format_number_scaled(1.5e-3, -3), "1.5");
  EXPECT_EQ(hem::format_number_scaled(217840.0, 3), "217.84");
  EXPECT_EQ(hem::format_number_scaled(-2.5e-4, -3), "-0.25");
  EXPECT_EQ(hem::format_number_scaled(1.0, 3), "0.001");
  EXPECT_EQ(hem::format_number_scaled(1e-9, -3), "1e-06");
  EXPECT_EQ(hem::format_number_scaled(123.0, -3), "123000");
  EXPECT_EQ(hem::format_number_scaled(1e20, -3), "1e+23");
  EXPECT_EQ(hem::format_number_scaled(0.0, -3), "0");
  EXPECT_EQ(hem::format_number_scaled(0.1, 0), "0.1");
  EXPECT_EQ(hem::format_number_scaled(std::nan(""), -3), "nan");
}

// Doubles of every magnitude and awkward digits.
std::vector<double> awkward_frf_doubles(std::size_t count, std::uint64_t seed) {
  return hem::test::awkward_doubles(count, seed,
                                    {0.1 + 0.2, 217840.12345678912, 1e-7, 2.2250738585072014e-308});
}

TEST(FrfCsv, WriteThenReadRoundTripsExactly) {
  const auto values = awkward_frf_doubles(4000, 11);
  std::vector<FrfPoint> points;
  for (std::size_t i = 0; i + 3 < values.size(); i += 4) {
    FrfPoint point;
    point.amplitude_m = std::abs(values[i]);
    point.frequency_hz = std::abs(values[i + 1]);
    point.stiffness_n_per_m = {values[i + 2], values[i + 3]};
    point.k_uncertainty_n_per_m = std::abs(values[i + 3]);
    point.k2_uncertainty_n_per_m = std::abs(values[i + 2]);
    point.thd = 0.1 + 0.2;
    point.n_periods = 32;
    point.extra["temperature_c"] = values[i];
    points.push_back(point);
  }
  std::ostringstream out;
  hem::write_frf_csv(out, points,
                     {.metadata = {{"sample", "S1"}},
                      .derived_properties = true,
                      .uncertainty_columns = true,
                      .thd_column = true,
                      .n_periods_column = true,
                      .extra_columns = {"temperature_c"}});
  const auto file = read_frf_text(out.str(), {.csv = {}, .extra_columns = {"temperature_c"}});
  EXPECT_EQ(hem::detect_csv_format(file.header), hem::CsvFormat::frf);
  EXPECT_EQ(file.header.metadata, (hem::CsvMetadata{{"sample", "S1"}}));
  ASSERT_EQ(file.points.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(file.points[i].amplitude_m, points[i].amplitude_m) << i;
    ASSERT_EQ(file.points[i].frequency_hz, points[i].frequency_hz) << i;
    ASSERT_EQ(file.points[i].stiffness_n_per_m, points[i].stiffness_n_per_m) << i;
    ASSERT_EQ(file.points[i].k_uncertainty_n_per_m, points[i].k_uncertainty_n_per_m) << i;
    ASSERT_EQ(file.points[i].k2_uncertainty_n_per_m, points[i].k2_uncertainty_n_per_m) << i;
    ASSERT_EQ(file.points[i].thd, points[i].thd) << i;
    ASSERT_EQ(file.points[i].n_periods, 32.0) << i;
    ASSERT_EQ(file.points[i].extra.at("temperature_c"), values[4 * i]) << i;
  }
}

TEST(FrfCsv, DefaultWriterColumnsAreUnchanged) {
  FrfPoint point;
  point.amplitude_m = 1e-3;
  point.frequency_hz = 10;
  point.stiffness_n_per_m = {200e3, 30e3};
  std::ostringstream out;
  hem::FrfCsvOptions options;
  options.metadata = {{"sample", "S1"}};
  hem::write_frf_csv(out, {point}, options);
  std::istringstream lines(out.str());
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "# hem-frf v1");
  std::getline(lines, line);
  EXPECT_EQ(line, "# sample: S1");
  std::getline(lines, line);
  EXPECT_EQ(line,
            "amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm,modulus_n_per_mm,loss_angle_deg,"
            "damping_ns_per_mm");
  std::getline(lines, line);
  EXPECT_TRUE(line.starts_with("1,10,200,30,")) << line;
}

TEST(FrfCsv, WriterNeedsTheUncertaintyItIsAskedFor) {
  FrfPoint point;
  point.amplitude_m = 1e-3;
  point.frequency_hz = 10;
  point.stiffness_n_per_m = {200e3, 30e3};
  point.k_uncertainty_n_per_m = 5;
  std::ostringstream out;
  hem::FrfCsvOptions options;
  options.uncertainty_columns = true;
  const auto message = invalid_input_message([&] { hem::write_frf_csv(out, {point}, options); });
  EXPECT_TRUE(contains(message, "1 mm, 10 Hz has no value for k2_uncertainty_n_per_mm"));
}

}  // namespace
