// Rig profiles on files written the way rig software writes them (tests/data/rig-exports: an
// MTS TestSuite-style dwell, an Instron WaveMatrix-style test, an LMS Test.Lab-style FRF
// export, a headerless analyser file): the numbers in SI against values worked out by hand from
// the files' text, and the errors (line, column) for a bad cell, a wrong unit, a missing column.

#include "hem/io/rig_import.hpp"

#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <vector>

#include "hem/io/builtin_rig_profiles.hpp"
#include "hem/io/rig_profile_detection.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace {

using hem::CsvFormat;
using hem::DwellSignals;
using hem::RigProfile;
using hem::RigUnit;
using hem::test::contains;
using hem::test::invalid_input_message;

std::string rig_export(const std::string& name) {
  return hem::test::read_file(hem::test::data_dir() / "rig-exports" / name);
}

const RigProfile& builtin_profile(const std::string& name) {
  for (const auto& p : hem::builtin_rig_profiles()) {
    if (p.name == name) return p;
  }
  throw std::runtime_error("no built-in profile " + name);
}

struct RigDwells {
  hem::RigFileRead file;
  std::vector<DwellSignals> dwells;
};

RigDwells read_dwells(const std::string& text, const RigProfile& profile,
                      std::size_t first_rows = 0) {
  std::istringstream in(text);
  RigDwells out;
  hem::RigReadOptions options;
  options.first_rows = first_rows;
  out.file = hem::stream_rig_timeseries(
      in, profile, [&](DwellSignals&& d) { out.dwells.push_back(std::move(d)); }, options);
  return out;
}

hem::RigFrf read_points(const std::string& text, const RigProfile& profile,
                        std::size_t first_rows = 0) {
  std::istringstream in(text);
  hem::RigReadOptions options;
  options.first_rows = first_rows;
  return hem::read_rig_frf(in, profile, options);
}

std::string rig_replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the text");
  return text.replace(at, from.size(), to);
}

// K* = |K| e^{j phi} in N/m of |K| in N/mm and phi in degrees, as the fixtures were made.
std::complex<double> rig_stiffness(double modulus_n_per_mm, double loss_angle_deg) {
  return std::polar(modulus_n_per_mm * 1e3, hem::units::deg_to_rad(loss_angle_deg));
}

TEST(RigImport, MtsTestSuiteDwellInSi) {
  const auto read = read_dwells(rig_export("mts-testsuite-dwell-1.csv"),
                                builtin_profile("mts-testsuite-timeseries"), 3);
  ASSERT_EQ(read.dwells.size(), 1u);
  const DwellSignals& dwell = read.dwells[0];
  // From the metadata rows "Amplitude (mm)","0.1" and "Frequency (Hz)","20".
  EXPECT_EQ(dwell.amplitude_m, 1e-4);
  EXPECT_EQ(dwell.frequency_hz, 20.0);
  EXPECT_EQ(dwell.first_line, 11u);
  ASSERT_EQ(dwell.time_s.size(), 1024u);
  // Line 12: "0.0015625","0.019509","0.043493" in sec, mm, kN: the decimal point moved, exactly.
  EXPECT_EQ(dwell.time_s[1], 0.0015625);
  EXPECT_EQ(dwell.displacement_m[1], 1.9509e-5);
  EXPECT_EQ(dwell.force_n[1], 43.493);
  // The same rows, kept for a preview, in rig_row_columns' order.
  ASSERT_EQ(read.file.first_rows.size(), 3u);
  EXPECT_EQ(read.file.first_rows[1].line, 12u);
  EXPECT_EQ(read.file.first_rows[1].values,
            (std::vector<double>{1e-4, 20.0, 0.0015625, 1.9509e-5, 43.493}));
  EXPECT_EQ(read.file.row_count, 1024u);
  EXPECT_EQ(read.file.header.line, 9u);
  // Every metadata row is kept; the profile's two are renamed to hem's keys.
  EXPECT_EQ(hem::find_metadata(read.file.header.metadata, "sample"), "HEM-A12");
  EXPECT_EQ(hem::find_metadata(read.file.header.metadata, "protocol"), "HEM dynamic stiffness");
  EXPECT_EQ(hem::find_metadata(read.file.header.metadata, "Operator"), "K. Weber");
  // The signals were written from K* = 1200 N/mm at 10 degrees, six decimals of mm and kN:
  // their rounding leaves 1.0e-6 of K*.
  const auto point = hem::estimate_dwell(dwell).point;
  EXPECT_TRUE(hem::test::near_rel(point.stiffness_n_per_m, rig_stiffness(1200, 10), 1e-5));
}

TEST(RigImport, WaveMatrixTestSplitIntoDwellsByStep) {
  const auto read = read_dwells(rig_export("instron-wavematrix-test.csv"),
                                builtin_profile("instron-wavematrix-timeseries"));
  ASSERT_EQ(read.dwells.size(), 3u);
  const double amplitudes_m[] = {1e-4, 1e-4, 5e-4};
  const double frequencies_hz[] = {20, 30, 20};
  const std::complex<double> expected[] = {rig_stiffness(1200, 10), rig_stiffness(1500, 18),
                                           rig_stiffness(1100, 8)};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read.dwells[i].amplitude_m, amplitudes_m[i]) << i;
    EXPECT_EQ(read.dwells[i].frequency_hz, frequencies_hz[i]) << i;
    EXPECT_EQ(read.dwells[i].first_line, 8 + 1024 * i) << i;
    EXPECT_EQ(read.dwells[i].time_s.size(), 1024u);
    const auto point = hem::estimate_dwell(read.dwells[i]).point;
    EXPECT_TRUE(hem::test::near_rel(point.stiffness_n_per_m, expected[i], 1e-5)) << i;
  }
  // Line 9: 0.0015625,0,1,0.019509,43.4926,... in s, mm, N.
  EXPECT_EQ(read.dwells[0].displacement_m[1], 1.9509e-5);
  EXPECT_EQ(read.dwells[0].force_n[1], 43.4926);
  EXPECT_EQ(hem::find_metadata(read.file.header.metadata, "sample"), "HEM-A12");
}

TEST(RigImport, LmsTestLabFrfWithSemicolonsAndDecimalCommas) {
  const auto read =
      read_points(rig_export("lms-testlab-frf.csv"), builtin_profile("lms-testlab-frf"), 2);
  ASSERT_EQ(read.points.size(), 20u);
  // Line 12: "20;0,1;778,035;31,70": |K| 778.035 N/mm at 31.70 degrees.
  const auto& p = read.points[3];
  EXPECT_EQ(p.frequency_hz, 20.0);
  EXPECT_EQ(p.amplitude_m, 1e-4);
  const double phi = 31.70 * hem::units::kPi / 180;
  EXPECT_TRUE(hem::test::near_rel(p.stiffness_n_per_m.real(), 778035 * std::cos(phi), 1e-14));
  EXPECT_TRUE(hem::test::near_rel(p.stiffness_n_per_m.imag(), 778035 * std::sin(phi), 1e-14));
  // Line 19: "5;1,0;310,844;32,22".
  EXPECT_EQ(read.points[10].amplitude_m, 1e-3);
  EXPECT_TRUE(hem::test::near_rel(std::abs(read.points[10].stiffness_n_per_m), 310844, 1e-14));
  EXPECT_EQ(read.file.first_rows[0].line, 9u);
  EXPECT_EQ(read.file.header.line, 8u);
  // The byte-order mark is not part of the first key; decimal commas stay as written.
  EXPECT_EQ(hem::find_metadata(read.file.header.metadata, "Original project"), "HEM-2026-11");
  EXPECT_EQ(hem::find_metadata(read.file.header.metadata, "sample"), "HEM-A12");
  EXPECT_EQ(hem::find_metadata(read.file.header.metadata, "Temperature [\u00b0C]"), "23,5");
}

// A headerless analyser file: tabs, columns by position, µm, kN/mm and tan δ.
RigProfile analyser_profile() {
  RigProfile p;
  p.name = "analyser-loss-factor";
  p.kind = CsvFormat::frf;
  p.delimiter = hem::FieldDelimiter::tab;
  p.frequency = hem::RigValueSource{hem::RigColumn{"", 1}, "", RigUnit::hz};
  p.amplitude = hem::RigValueSource{hem::RigColumn{"", 2}, "", RigUnit::um};
  p.modulus = hem::RigValueSource{hem::RigColumn{"", 3}, "", RigUnit::kn_per_mm};
  p.loss = hem::RigValueSource{hem::RigColumn{"", 4}, "", RigUnit::tan_delta};
  return p;
}

TEST(RigImport, LossFactorMicrometresAndKiloNewtonsPerMillimetreByPosition) {
  const auto read = read_points(rig_export("analyser-loss-factor.txt"), analyser_profile());
  ASSERT_EQ(read.points.size(), 3u);
  // Line 1: "10 100 0.538475 0.85794": 100 µm, |K| = 538475 N/m, k' = |K| sin(atan(tan δ)).
  const auto& p = read.points[0];
  EXPECT_EQ(p.amplitude_m, 1e-4);
  EXPECT_EQ(p.frequency_hz, 10.0);
  const double tan_delta = 0.85794;
  EXPECT_TRUE(hem::test::near_rel(p.stiffness_n_per_m.imag(),
                                  538475 * std::sin(std::atan(tan_delta)), 1e-14));
  EXPECT_TRUE(hem::test::near_rel(p.stiffness_n_per_m.real(),
                                  538475 / std::sqrt(1 + tan_delta * tan_delta), 1e-14));
  EXPECT_TRUE(hem::test::near_rel(p.stiffness_n_per_m.imag() / p.stiffness_n_per_m.real(),
                                  tan_delta, 1e-14));
  EXPECT_TRUE(read.file.header.columns.empty());
  EXPECT_EQ(read.file.header.line, 0u);
}

// Milliseconds, micrometres and kN, a dwell per file from `key;value` metadata, `k` and `k2`.
TEST(RigImport, MillisecondsMicrometresAndKiloNewtons) {
  RigProfile p;
  p.name = "ms-um-kn";
  p.delimiter = hem::FieldDelimiter::semicolon;
  p.skip_lines = 1;
  p.time = hem::RigValueSource{hem::RigColumn{"t", 0}, "", RigUnit::ms};
  p.displacement = hem::RigValueSource{hem::RigColumn{"x", 0}, "", RigUnit::um};
  p.force = hem::RigValueSource{hem::RigColumn{"F", 0}, "", RigUnit::kn};
  p.amplitude = hem::RigValueSource{std::nullopt, "A:", RigUnit::um};
  p.frequency = hem::RigValueSource{std::nullopt, "f", RigUnit::hz};
  std::string text = "a title line; with a semicolon\nA:;50 um\nf;10Hz\nt;x;F\n";
  for (int i = 0; i < 64; ++i) {  // 2 periods of 10 Hz, 32 points each
    const double t_ms = i * 3.125;
    text += std::to_string(t_ms) + ";" +
            std::to_string(50 * std::sin(2 * hem::units::kPi * t_ms / 100)) + ";0.0" +
            std::to_string(i % 10) + "\n";
  }
  const auto read = read_dwells(text, p);
  ASSERT_EQ(read.dwells.size(), 1u);
  EXPECT_EQ(read.dwells[0].amplitude_m, 5e-5);
  EXPECT_EQ(read.dwells[0].frequency_hz, 10.0);
  EXPECT_EQ(read.dwells[0].time_s[1], 0.003125);  // "3.125000" ms
  EXPECT_EQ(read.dwells[0].force_n[3], 30.0);     // "0.03" kN
  EXPECT_EQ(read.file.header.line, 4u);

  RigProfile rectangular;
  rectangular.name = "k-k2";
  rectangular.kind = CsvFormat::frf;
  rectangular.amplitude = hem::RigValueSource{hem::RigColumn{"A (mm)", 0}, "", RigUnit::mm};
  rectangular.frequency = hem::RigValueSource{hem::RigColumn{"f (Hz)", 0}, "", RigUnit::hz};
  rectangular.k = hem::RigValueSource{hem::RigColumn{"k (N/m)", 0}, "", RigUnit::n_per_m};
  rectangular.k2 = hem::RigValueSource{hem::RigColumn{"k2 (N/m)", 0}, "", RigUnit::n_per_m};
  const auto points =
      read_points("f (Hz),k (N/m),k2 (N/m),A (mm)\n20,1.5e5,-3e4,0.25\n", rectangular);
  ASSERT_EQ(points.points.size(), 1u);
  EXPECT_EQ(points.points[0].stiffness_n_per_m, std::complex<double>(1.5e5, -3e4));
  EXPECT_EQ(points.points[0].amplitude_m, 2.5e-4);
}

// Column-aligned text (runs of blanks), and quoted fields that hold the delimiter or a quote.
TEST(RigImport, WhitespaceColumnsAndQuotedDelimiters) {
  RigProfile aligned;
  aligned.name = "aligned";
  aligned.kind = CsvFormat::frf;
  aligned.delimiter = hem::FieldDelimiter::whitespace;
  aligned.frequency = hem::RigValueSource{hem::RigColumn{"f", 0}, "", RigUnit::hz};
  aligned.amplitude = hem::RigValueSource{hem::RigColumn{"A", 0}, "", RigUnit::mm};
  aligned.modulus = hem::RigValueSource{hem::RigColumn{"K", 0}, "", RigUnit::n_per_mm};
  aligned.loss = hem::RigValueSource{hem::RigColumn{"phi", 0}, "", RigUnit::rad};
  const auto points = read_points(
      "  Operator   \"A. \"\"Al\"\" Schulz\"\n    f      A      K    phi\n"
      "   10    0.1    500    0.5  \n\t20\t0.1\t600\t0.25\n",
      aligned);
  ASSERT_EQ(points.points.size(), 2u);
  EXPECT_TRUE(hem::test::near_rel(points.points[0].stiffness_n_per_m, std::polar(5e5, 0.5), 1e-15));
  EXPECT_TRUE(
      hem::test::near_rel(points.points[1].stiffness_n_per_m, std::polar(6e5, 0.25), 1e-15));
  EXPECT_EQ(hem::find_metadata(points.file.header.metadata, "Operator"), "A. \"Al\" Schulz");

  RigProfile quoted = builtin_profile("lms-testlab-frf");
  quoted.name = "quoted";
  const auto read = read_points(
      "\"Specimen\";\"HEM;A12\"\nFrequency [Hz];Amplitude [mm];\"Dynamic stiffness [N/mm]\";"
      "Loss angle [deg]\n\"5\";0,1;\"352,306\";38,08\n",
      quoted);
  ASSERT_EQ(read.points.size(), 1u);
  EXPECT_TRUE(hem::test::near_rel(std::abs(read.points[0].stiffness_n_per_m), 352306, 1e-15));
  EXPECT_EQ(hem::find_metadata(read.file.header.metadata, "sample"), "HEM;A12");
}

TEST(RigImport, ABadCellIsNamedByLineAndColumn) {
  const RigProfile& lms = builtin_profile("lms-testlab-frf");
  const std::string lms_text = rig_export("lms-testlab-frf.csv");
  EXPECT_EQ(
      invalid_input_message([&] { read_points(rig_replaced(lms_text, "15;0,1", "l5;0,1"), lms); }),
      "line 11, column 1 (Frequency [Hz]): 'l5' is not a number");
  EXPECT_EQ(invalid_input_message([&] {
              read_points(rig_replaced(lms_text, "20;0,1;778,035", "20;0,1;778.035"), lms);
            }),
            "line 12, column 3 (Dynamic stiffness [N/mm]): '778.035' has a point; the numbers of "
            "profile 'lms-testlab-frf' have a decimal comma (and no thousands separators)");
  EXPECT_EQ(
      invalid_input_message([&] { read_points(rig_replaced(lms_text, "25;0,1", "25;0"), lms); }),
      "line 13, column 2 (Amplitude [mm]): '0' is not greater than zero");
  EXPECT_EQ(invalid_input_message([&] { read_points(rig_replaced(lms_text, ";27,59", ""), lms); }),
            "line 13, column 4 (Loss angle [deg]): missing value: the row has 3 fields, the "
            "header 4");
  const RigProfile& mts = builtin_profile("mts-testsuite-timeseries");
  const std::string mts_text = rig_export("mts-testsuite-dwell-1.csv");
  EXPECT_EQ(invalid_input_message(
                [&] { read_dwells(rig_replaced(mts_text, "\"0.043493\"", "\"0.0434x3\""), mts); }),
            "line 12, column 3 (Axial Force): '0.0434x3' is not a number");
  EXPECT_EQ(invalid_input_message([&] {
              read_dwells(rig_replaced(mts_text, "\"0.0031250\"", "\"0.0015625\""), mts);
            }),
            "line 13, column 1 (Time): time 0.0015625 (0.0015625 s) is not after the previous "
            "row's 0.0015625 s (time must increase strictly within a dwell)");
  EXPECT_EQ(invalid_input_message(
                [&] { read_dwells(rig_replaced(mts_text, "\"0.043493\"", "\"0.043493"), mts); }),
            "line 12: a quoted field is not closed on its line (column 3)");
  EXPECT_EQ(invalid_input_message(
                [&] { read_dwells(rig_replaced(mts_text, "\"0.019509\"", "\"0.019509"), mts); }),
            "line 12: text after the closing quote of column 2");
}

TEST(RigImport, AWrongUnitIsNamed) {
  const RigProfile& mts = builtin_profile("mts-testsuite-timeseries");
  const std::string mts_text = rig_export("mts-testsuite-dwell-1.csv");
  // The units row says N where the profile reads kN.
  EXPECT_EQ(
      invalid_input_message([&] {
        read_dwells(rig_replaced(mts_text, "\"sec\",\"mm\",\"kN\"", "\"sec\",\"mm\",\"N\""), mts);
      }),
      "line 10, column 3 (Axial Force): the units row gives 'N'; profile "
      "'mts-testsuite-timeseries' reads force in kN (the file is in N: choose or make a profile "
      "that reads force in it)");
  EXPECT_EQ(invalid_input_message([&] {
              read_dwells(rig_replaced(mts_text, "\"sec\",\"mm\",\"kN\"", "\"sec\",\"in\",\"kN\""),
                          mts);
            }),
            "line 10, column 2 (Axial Displacement): the units row gives 'in'; profile "
            "'mts-testsuite-timeseries' reads displacement in mm");
  // A metadata value with a unit of its own.
  EXPECT_EQ(invalid_input_message([&] {
              read_dwells(rig_replaced(mts_text, "\"Amplitude (mm)\",\"0.1\"",
                                       "\"Amplitude (mm)\",\"100 um\""),
                          mts);
            }),
            "line 6, column 2 (Amplitude (mm)): '100 um' is in 'um'; profile "
            "'mts-testsuite-timeseries' reads the amplitude in mm");
  // A column by position whose name says another unit of the same quantity.
  RigProfile by_position = builtin_profile("instron-wavematrix-timeseries");
  by_position.name = "load-by-position";
  by_position.force = hem::RigValueSource{hem::RigColumn{"", 5}, "", RigUnit::kn};
  EXPECT_EQ(invalid_input_message(
                [&] { read_dwells(rig_export("instron-wavematrix-test.csv"), by_position); }),
            "line 7, column 5 (Load (N)): the column's name gives its unit as N; profile "
            "'load-by-position' reads force in kN");
}

TEST(RigImport, AMissingColumnOrMetadataRowIsNamed) {
  const std::string wavematrix = rig_export("instron-wavematrix-test.csv");
  const RigProfile& instron = builtin_profile("instron-wavematrix-timeseries");
  EXPECT_EQ(invalid_input_message([&] {
              read_dwells(rig_replaced(wavematrix, "\"Load (N)\"", "\"Load (kN)\""), instron);
            }),
            "line 7 (the closest to a header row): missing column 'Load (N)' (mapping.force); the "
            "row has: Total Time (s), Total Cycles, Step, Position (mm), Load (kN), Amplitude "
            "(mm), Frequency (Hz) (no header row with the columns of profile "
            "'instron-wavematrix-timeseries' ('Total Time (s)', 'Position (mm)', 'Load (N)', "
            "'Amplitude (mm)', 'Frequency (Hz)', 'Step') in lines 1-1000)");
  RigProfile at_line = instron;
  at_line.name = "at-line-7";
  at_line.header_line = 7;
  EXPECT_TRUE(contains(invalid_input_message([&] {
                         read_dwells(rig_replaced(wavematrix, "\"Step\"", "\"Block\""), at_line);
                       }),
                       "line 7 (header row): missing column 'Step' (dwell_column of profile "
                       "'at-line-7'; the header has: Total Time (s), Total Cycles, Block,"));
  const RigProfile& mts = builtin_profile("mts-testsuite-timeseries");
  EXPECT_EQ(invalid_input_message([&] {
              read_dwells(rig_replaced(rig_export("mts-testsuite-dwell-1.csv"),
                                       "\"Frequency (Hz)\",\"20\"\r\n", ""),
                          mts);
            }),
            "line 8 (header row): no metadata row 'Frequency (Hz)' before the header (profile "
            "'mts-testsuite-timeseries' reads the frequency there; the file has Test Name, Test "
            "Run Name, Specimen Name, Station Name, Operator, Amplitude (mm))");
}

TEST(RigImport, ADwellChecksAsHemTimeseriesDoes) {
  const RigProfile& instron = builtin_profile("instron-wavematrix-timeseries");
  const std::string wavematrix = rig_export("instron-wavematrix-test.csv");
  // The amplitude column changes within step 1.
  EXPECT_EQ(invalid_input_message([&] {
              read_dwells(rig_replaced(wavematrix, "0.0031250,0,1,0.038268,64.4760,0.1,20",
                                       "0.0031250,0,1,0.038268,64.4760,0.2,20"),
                          instron);
            }),
            "line 10, column 6 (Amplitude (mm)): the amplitude changes within the dwell '1' of "
            "Step that began at line 8 (a dwell's amplitude and frequency are its command: one "
            "each)");
  // A dwell of one period.
  std::string text = rig_export("mts-testsuite-dwell-1.csv");
  text = text.substr(0, text.find("\"0.0500000\""));
  EXPECT_EQ(invalid_input_message(
                [&] { read_dwells(text, builtin_profile("mts-testsuite-timeseries")); }),
            "line 42, column 1 (Time): the dwell of lines 11-42 (0.1 mm, 20 Hz) spans 1 periods; "
            "at least 2 are needed");
}

TEST(RigImport, ProfilesThatCannotReadAreRefusedNamingTheKey) {
  const auto message = [](RigProfile p) {
    return invalid_input_message([&] { hem::validate_rig_profile(p); });
  };
  RigProfile lms = builtin_profile("lms-testlab-frf");
  lms.delimiter = hem::FieldDelimiter::comma;
  EXPECT_TRUE(contains(message(lms),
                       "profile 'lms-testlab-frf': decimal_separator: a decimal "
                       "comma needs another delimiter than the comma"));
  lms = builtin_profile("lms-testlab-frf");
  lms.loss->unit = RigUnit::mm;
  EXPECT_EQ(message(lms),
            "profile 'lms-testlab-frf': mapping.loss.unit: 'mm' is a unit of length; loss takes "
            "deg, rad, tan_delta");
  lms = builtin_profile("lms-testlab-frf");
  lms.loss.reset();
  EXPECT_EQ(message(lms),
            "profile 'lms-testlab-frf': mapping: missing loss (the modulus needs "
            "its loss angle or loss factor)");
  lms = builtin_profile("lms-testlab-frf");
  lms.k = lms.modulus;
  EXPECT_EQ(message(lms),
            "profile 'lms-testlab-frf': mapping: give modulus and loss, or k and "
            "k2, not both");
  RigProfile mts = builtin_profile("mts-testsuite-timeseries");
  mts.force.reset();
  EXPECT_EQ(message(mts),
            "profile 'mts-testsuite-timeseries': mapping: missing force (a "
            "timeseries profile maps time, displacement, force, amplitude and "
            "frequency)");
  mts = builtin_profile("mts-testsuite-timeseries");
  mts.force = hem::RigValueSource{std::nullopt, "Force", RigUnit::kn};
  EXPECT_TRUE(contains(message(mts), "mapping.force: force is read from a column"));
  mts = builtin_profile("mts-testsuite-timeseries");
  mts.displacement->column->name = "Time";
  EXPECT_EQ(message(mts),
            "profile 'mts-testsuite-timeseries': mapping.displacement: column "
            "'Time' is read already by mapping.time");
  mts = builtin_profile("mts-testsuite-timeseries");
  mts.name = "hem";
  EXPECT_TRUE(contains(message(mts), "name: 'hem' names hem's own formats"));
  mts.name = "with space";
  EXPECT_TRUE(contains(message(mts), "name: letters, digits and . _ - only"));
  RigProfile analyser = analyser_profile();
  analyser.units_row = true;
  EXPECT_EQ(message(analyser),
            "profile 'analyser-loss-factor': units_row: a units row is under a "
            "header row: set header_line");
  for (const auto& p : hem::builtin_rig_profiles())
    EXPECT_NO_THROW(hem::validate_rig_profile(p)) << p.name;
}

TEST(RigImport, DetectsTheOneProfileAFileMatches) {
  const auto builtins = hem::builtin_rig_profiles();
  const auto detected = [&](const std::string& text) -> std::string {
    const auto index = hem::detect_profile(text, builtins);
    return index ? builtins[*index].name : "none";
  };
  EXPECT_EQ(detected(rig_export("mts-testsuite-dwell-2.csv")), "mts-testsuite-timeseries");
  EXPECT_EQ(detected(rig_export("instron-wavematrix-test.csv")), "instron-wavematrix-timeseries");
  EXPECT_EQ(detected(rig_export("lms-testlab-frf.csv")), "lms-testlab-frf");
  // hem's own formats and a headerless file name no profile.
  EXPECT_EQ(detected("# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n1,2,3,4\n"),
            "none");
  EXPECT_EQ(detected(rig_export("analyser-loss-factor.txt")), "none");

  // Two profiles for the same names: the decimal separator tells them apart; where nothing
  // does, neither is chosen.
  std::vector<RigProfile> profiles(builtins.begin(), builtins.end());
  RigProfile points = builtin_profile("lms-testlab-frf");
  points.name = "lms-testlab-frf-points";
  points.decimal_separator = '.';
  profiles.push_back(points);
  const std::string lms_text = rig_export("lms-testlab-frf.csv");
  EXPECT_EQ(hem::matching_rig_profiles(lms_text, profiles), std::vector<std::size_t>{2});
  RigProfile twin = builtin_profile("lms-testlab-frf");
  twin.name = "lms-testlab-frf-twin";
  profiles.push_back(twin);
  EXPECT_EQ(hem::matching_rig_profiles(lms_text, profiles), (std::vector<std::size_t>{2, 4}));
  EXPECT_FALSE(hem::detect_profile(lms_text, profiles));
}

TEST(RigUnits, SpellingsOfRigSoftware) {
  EXPECT_EQ(hem::parse_rig_unit("sec"), RigUnit::s);
  EXPECT_EQ(hem::parse_rig_unit(" (mm) "), RigUnit::mm);
  EXPECT_EQ(hem::parse_rig_unit("[N/mm]"), RigUnit::n_per_mm);
  EXPECT_EQ(hem::parse_rig_unit("KN"), RigUnit::kn);
  EXPECT_EQ(hem::parse_rig_unit("\xC2\xB5m"), RigUnit::um);
  EXPECT_EQ(hem::parse_rig_unit("\xCE\xBCm"), RigUnit::um);
  EXPECT_EQ(hem::parse_rig_unit("\xC2\xB0"), RigUnit::deg);
  EXPECT_EQ(hem::parse_rig_unit("tan \xCE\xB4"), RigUnit::tan_delta);
  EXPECT_FALSE(hem::parse_rig_unit("lbf"));
  EXPECT_FALSE(hem::parse_rig_unit(""));
  EXPECT_EQ(hem::decimal_exponent(RigUnit::kn_per_mm), 6);
  EXPECT_EQ(hem::decimal_exponent(RigUnit::um), -6);
  EXPECT_EQ(hem::units_of(hem::RigQuantity::force), "N, kN");
}

}  // namespace
