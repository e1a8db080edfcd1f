#include "hem/io/builtin_rig_profiles.hpp"

#include <vector>

namespace hem {
namespace {

RigValueSource builtin_column(std::string name, RigUnit unit) {
  return {RigColumn{std::move(name), 0}, "", unit};
}

RigValueSource builtin_metadata(std::string key, RigUnit unit) {
  return {std::nullopt, std::move(key), unit};
}

// MTS TestSuite-style: every field quoted, a block of "Name","Value" rows, the channel names
// and a units row under them, one file per dwell with its command in the block.
RigProfile mts_testsuite_timeseries() {
  RigProfile p;
  p.name = "mts-testsuite-timeseries";
  p.description =
      "MTS TestSuite-style CSV export of one sine dwell: quoted fields, \"Name\",\"Value\" test "
      "metadata rows, channel names Time, Axial Displacement, Axial Force with a units row "
      "(sec, mm, kN) under them; the dwell's amplitude and frequency in the metadata";
  p.kind = CsvFormat::timeseries;
  p.delimiter = FieldDelimiter::comma;
  p.units_row = true;
  p.time = builtin_column("Time", RigUnit::s);
  p.displacement = builtin_column("Axial Displacement", RigUnit::mm);
  p.force = builtin_column("Axial Force", RigUnit::kn);
  p.amplitude = builtin_metadata("Amplitude (mm)", RigUnit::mm);
  p.frequency = builtin_metadata("Frequency (Hz)", RigUnit::hz);
  p.metadata_keys = {{"Specimen Name", "sample"}, {"Test Name", "protocol"}};
  return p;
}

// Instron WaveMatrix-style: a block of "Name","Value" rows, the units in the column names, a
// whole test in one file, the dwells numbered by the Step column.
RigProfile instron_wavematrix_timeseries() {
  RigProfile p;
  p.name = "instron-wavematrix-timeseries";
  p.description =
      "Instron WaveMatrix-style CSV export of a whole test: a block of test metadata rows, the "
      "units in the column names (Total Time (s), Position (mm), Load (N)), each dwell a Step "
      "with its Amplitude (mm) and Frequency (Hz) in columns";
  p.kind = CsvFormat::timeseries;
  p.delimiter = FieldDelimiter::comma;
  p.time = builtin_column("Total Time (s)", RigUnit::s);
  p.displacement = builtin_column("Position (mm)", RigUnit::mm);
  p.force = builtin_column("Load (N)", RigUnit::n);
  p.amplitude = builtin_column("Amplitude (mm)", RigUnit::mm);
  p.frequency = builtin_column("Frequency (Hz)", RigUnit::hz);
  p.dwell_column = RigColumn{"Step", 0};
  p.metadata_keys = {{"Specimen label", "sample"}, {"Method", "protocol"}};
  return p;
}

// LMS Test.Lab-style: semicolons, decimal commas, a block of "key;value" rows, the units in
// brackets in the column names, one row per point of a stepped-sine test.
RigProfile lms_testlab_frf() {
  RigProfile p;
  p.name = "lms-testlab-frf";
  p.description =
      "LMS Test.Lab-style FRF export: semicolons and decimal commas, key;value rows of the "
      "project, section and run, then Frequency [Hz];Amplitude [mm];Dynamic stiffness "
      "[N/mm];Loss angle [deg]";
  p.kind = CsvFormat::frf;
  p.delimiter = FieldDelimiter::semicolon;
  p.decimal_separator = ',';
  p.frequency = builtin_column("Frequency [Hz]", RigUnit::hz);
  p.amplitude = builtin_column("Amplitude [mm]", RigUnit::mm);
  p.modulus = builtin_column("Dynamic stiffness [N/mm]", RigUnit::n_per_mm);
  p.loss = builtin_column("Loss angle [deg]", RigUnit::deg);
  p.metadata_keys = {{"Specimen", "sample"}};
  return p;
}

}  // namespace

std::span<const RigProfile> builtin_rig_profiles() {
  static const std::vector<RigProfile> profiles{mts_testsuite_timeseries(),
                                                instron_wavematrix_timeseries(), lms_testlab_frf()};
  return profiles;
}

}  // namespace hem
