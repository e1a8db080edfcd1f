#pragma once
// A rig profile: how to read the delimited file a test rig's own software writes (MTS, Instron,
// an LMS export: columns named by that software, kN, mm or µm, a loss angle or a loss factor,
// semicolons and decimal commas, a header block of test metadata) into the same time signals or
// dynamic-stiffness points that hem's own formats give (docs/formats.md, "Rig profiles"). The
// reader is rig_import.hpp; profiles are stored by name (db), their JSON form is the server's.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hem/io/csv_reader.hpp"
#include "hem/io/rig_units.hpp"

namespace hem {

// What separates the fields of a line. `whitespace`: any run of blanks (a column-aligned text
// export); the others one character each.
enum class FieldDelimiter { comma, semicolon, tab, pipe, whitespace };

// ",", ";", "\t", "|", "whitespace".
std::string_view to_string(FieldDelimiter delimiter);

// A column of the file: by its name in the header row (exact, once quotes and surrounding blanks
// are taken off), or by its 1-based position when `name` is empty.
struct RigColumn {
  std::string name;
  std::size_t index = 0;
};

// Where a quantity is read: a column of every row, or a metadata row of the header block (one
// value for the file: one file per dwell), in `unit`.
struct RigValueSource {
  std::optional<RigColumn> column;
  std::string metadata_key;  // when there is no column: the row's key as the file writes it
  RigUnit unit = RigUnit::s;
};

struct RigProfile {
  std::string name;         // [A-Za-z0-9][A-Za-z0-9._-]*, at most 64 characters; not "hem"
  std::string description;  // for people: which software, which export
  CsvFormat kind = CsvFormat::timeseries;
  FieldDelimiter delimiter = FieldDelimiter::comma;
  char decimal_separator = '.';  // '.' or ',' (then the delimiter may not be a comma)
  // Lines ignored at the top of the file (a title), whatever they hold.
  std::size_t skip_lines = 0;
  // The 1-based line of the header row; 0: the first line (after skip_lines) that holds every
  // column the profile names; with columns by position only, 0 means the file has no header
  // row and its data begin after skip_lines.
  std::size_t header_line = 0;
  // A row of units right under the header row (as MTS TestSuite writes): each mapped column's
  // unit there must be the one the profile reads it in.
  bool units_row = false;

  // Time series: time, displacement and force from columns; amplitude and frequency (the
  // dwell's command) from columns or from metadata. FRF: amplitude and frequency (columns or
  // metadata), and either modulus |K| with loss (an angle in deg or rad, or tan δ), or k and k2
  // (the in-phase and out-of-phase stiffness), from columns.
  std::optional<RigValueSource> time, displacement, force;
  std::optional<RigValueSource> amplitude, frequency;
  std::optional<RigValueSource> modulus, loss, k, k2;
  // Time series: a new dwell starts where this column's text changes (a step or block number);
  // without it, where the amplitude or frequency changes, or (both from metadata) at the file.
  std::optional<RigColumn> dwell_column;

  // Metadata rows before the header row are `key<delimiter>value` (further fields are joined to
  // the value with a blank; a key's trailing ':' is dropped). Every one is kept with the run;
  // these are renamed: (key as the file writes it, hem's key), e.g. ("Specimen Name", "sample").
  std::vector<std::pair<std::string, std::string>> metadata_keys;
};

// The quantities a profile maps, with the key each has in the profile's JSON (`mapping.force`).
struct RigMappedQuantity {
  std::string_view key;
  const std::optional<RigValueSource>* source;
  RigQuantity quantity;
};
std::vector<RigMappedQuantity> mapped_quantities(const RigProfile& profile);
// The field of the quantity `key` ("force", "k2", ...), or nullptr for a key that is none.
std::optional<RigValueSource>* mapped_source(RigProfile& profile, std::string_view key);

// Throws InvalidInput naming the key (`mapping.loss`, `decimal_separator`) for a profile that
// cannot be read with: a bad name, a quantity its kind needs and does not map (or one it does
// not take), a unit of another quantity, a value from metadata where only columns can be, two
// quantities in one column, a decimal comma with comma delimiters, a units row or metadata
// without a header row.
void validate_rig_profile(const RigProfile& profile);

// Whether the profile's files are each one part of a run (a dwell, or an amplitude's sweep):
// it reads a dwell's amplitude or frequency from metadata. Several such files make one run.
bool files_are_parts_of_a_run(const RigProfile& profile);

}  // namespace hem
