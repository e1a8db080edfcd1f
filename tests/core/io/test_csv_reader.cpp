#include "hem/io/csv_reader.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>
#include <streambuf>
#include <string>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace {

using hem::CsvFormat;
using hem::CsvReader;
using hem::CsvReaderOptions;

using hem::test::contains;
using hem::test::invalid_input_message;

// Reads every row of `text`, parsing each field of it as a number.
void read_all_numbers(const std::string& text, CsvReaderOptions options = {}) {
  std::istringstream in(text);
  CsvReader reader(in, options);
  while (reader.next_row()) {
    for (std::size_t column = 0; column < reader.header().columns.size(); ++column) {
      (void)reader.number(column);
    }
  }
}

// A header row "c0,c1,...": `count` distinct column names.
std::string numbered_columns(int count) {
  std::string header;
  for (int i = 0; i < count; ++i)
    header.append(i == 0 ? "c" : ",c").append(std::to_string(i));
  return header;
}

TEST(CsvReader, ReadsCommentsMetadataHeaderAndRows) {
  std::istringstream in(
      "# hem-timeseries v1\n# sample: S1\n#preload_n :  -500 \n# a note without a colon\n"
      "a,b , c\n1,2.5,-3e2\n\n4, 5 ,6\n");
  CsvReader reader(in);
  EXPECT_EQ(reader.header().format_line, "hem-timeseries v1");
  ASSERT_EQ(reader.header().metadata.size(), 2u);
  EXPECT_EQ(reader.header().metadata[0], (std::pair<std::string, std::string>{"sample", "S1"}));
  EXPECT_EQ(reader.header().metadata[1],
            (std::pair<std::string, std::string>{"preload_n", "-500"}));
  EXPECT_EQ(hem::find_metadata(reader.header().metadata, "preload_n"), "-500");
  EXPECT_FALSE(hem::find_metadata(reader.header().metadata, "absent"));
  EXPECT_EQ(reader.header().columns, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(reader.header().line, 5u);
  EXPECT_EQ(reader.find_column("c"), 2u);
  EXPECT_FALSE(reader.find_column("d"));

  ASSERT_TRUE(reader.next_row());
  EXPECT_EQ(reader.line(), 6u);
  EXPECT_EQ(reader.number(0), 1.0);
  EXPECT_EQ(reader.number(1), 2.5);
  EXPECT_EQ(reader.number(2), -300.0);
  ASSERT_TRUE(reader.next_row());  // the blank line 7 is skipped
  EXPECT_EQ(reader.line(), 8u);
  EXPECT_EQ(reader.field(1), "5");
  EXPECT_EQ(reader.number(2), 6.0);
  EXPECT_FALSE(reader.next_row());
  EXPECT_FALSE(reader.next_row());
}

TEST(CsvReader, CrlfAndLfGiveTheSameFields) {
  const std::string lf = "# hem-frf v1\n# k: v\nx,y\n1.25,2\n3,4";  // no final line ending
  std::string crlf;
  for (const char c : lf)
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  for (const auto& text : {lf, crlf}) {
    std::istringstream in(text);
    CsvReader reader(in);
    EXPECT_EQ(reader.header().format_line, "hem-frf v1");
    EXPECT_EQ(hem::find_metadata(reader.header().metadata, "k"), "v");
    EXPECT_EQ(reader.header().columns, (std::vector<std::string>{"x", "y"}));
    ASSERT_TRUE(reader.next_row());
    EXPECT_EQ(reader.number(0), 1.25);
    EXPECT_EQ(reader.field(1), "2");
    ASSERT_TRUE(reader.next_row());
    EXPECT_EQ(reader.number(1), 4.0);
    EXPECT_EQ(reader.line(), 5u);
    EXPECT_FALSE(reader.next_row());
  }
}

TEST(CsvReader, SkipsAUtf8ByteOrderMark) {
  std::istringstream in("\xEF\xBB\xBFtime_s,force_n\n0,1\n");
  CsvReader reader(in);
  EXPECT_EQ(reader.header().columns, (std::vector<std::string>{"time_s", "force_n"}));
}

TEST(CsvReader, ScaledNumbersShiftTheDecimalTextExactly) {
  std::istringstream in("v\n1.5\n2.5e2\n-1E-2\n+7\n0.1\n");
  CsvReader reader(in);
  const double expected[] = {1.5e-3, 0.25, -1e-5, 7e-3, 1e-4};
  for (const double value : expected) {
    ASSERT_TRUE(reader.next_row());
    EXPECT_EQ(reader.number(0, -3), value) << reader.field(0);
  }
  std::istringstream in_up("v\n217.84\n1e-3\n");
  CsvReader reader_up(in_up);
  ASSERT_TRUE(reader_up.next_row());
  EXPECT_EQ(reader_up.number(0, 3), 217840.0);
  ASSERT_TRUE(reader_up.next_row());
  EXPECT_EQ(reader_up.number(0, 3), 1.0);
}

TEST(CsvReader, PositiveNumberRejectsZeroAndNegative) {
  std::istringstream in("a,b\n0,-1\n");
  CsvReader reader(in);
  ASSERT_TRUE(reader.next_row());
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reader.positive_number(0); }),
                       "line 2, column 1 (a): '0' is not greater than zero"));
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reader.positive_number(1, -3); }),
                       "line 2, column 2 (b): '-1' is not greater than zero"));
}

TEST(CsvReader, TextInANumberNamesLineAndColumn) {
  const auto message = invalid_input_message(
      [] { read_all_numbers("# c\nt,x,y,displacement_mm\n1,2,3,4\n1,2,3,abc\n"); });
  EXPECT_TRUE(contains(message, "line 4, column 4 (displacement_mm): 'abc' is not a number"));
}

TEST(CsvReader, NanAndInfinityAreNotFiniteNumbers) {
  EXPECT_TRUE(contains(invalid_input_message([] { read_all_numbers("a,b\n1,nan\n"); }),
                       "line 2, column 2 (b): 'nan' is not a finite number"));
  EXPECT_TRUE(contains(invalid_input_message([] { read_all_numbers("a,b\n-inf,1\n"); }),
                       "line 2, column 1 (a): '-inf' is not a finite number"));
  // Scaled: "inf" takes no exponent, and is still reported as not finite.
  std::istringstream in("a\ninf\n");
  CsvReader reader(in);
  ASSERT_TRUE(reader.next_row());
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reader.number(0, -3); }),
                       "line 2, column 1 (a): 'inf' is not a finite number"));
}

TEST(CsvReader, OutOfRangeAndEmptyFields) {
  EXPECT_TRUE(contains(invalid_input_message([] { read_all_numbers("a,b\n1,1e400\n"); }),
                       "line 2, column 2 (b): '1e400' is out of the range"));
  EXPECT_TRUE(contains(invalid_input_message([] { read_all_numbers("a,b\n1,2\n,3\n"); }),
                       "line 3, column 1 (a): empty field"));
  EXPECT_TRUE(contains(invalid_input_message([] { read_all_numbers("a,b\n1,2e\n"); }),
                       "line 2, column 2 (b): '2e' is not a number"));
  EXPECT_TRUE(contains(invalid_input_message([] { read_all_numbers("a,b\n1,++2\n"); }),
                       "line 2, column 2 (b): '++2' is not a number"));
}

TEST(CsvReader, BlankFieldOfAScaledNumberIsAnEmptyField) {
  // A field of blanks trims to a view without data; the scaled parser copied from it (UBSan:
  // "null pointer passed as argument 2" to memcpy, seen in the asan preset).
  std::istringstream in("a,b\n  ,\t\n");
  CsvReader reader(in);
  ASSERT_TRUE(reader.next_row());
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reader.number(0, -3); }),
                       "line 2, column 1 (a): empty field, expected a number"));
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reader.positive_number(1, 3); }),
                       "line 2, column 2 (b): empty field, expected a number"));
}

TEST(CsvReader, ExponentBeyondAnyIntegerIsOutOfRange) {
  std::istringstream in("a\n1e99999999999999999999\n");
  CsvReader reader(in);
  ASSERT_TRUE(reader.next_row());
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reader.number(0, -3); }),
                       "line 2, column 1 (a): '1e99999999999999999999' is out of the range"));
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reader.number(0); }),
                       "line 2, column 1 (a): '1e99999999999999999999' is out of the range"));
}

TEST(CsvReader, LatinOneCommentIsNotUtf8) {
  // "J\xE4ger" is "Jäger" saved as latin-1: metadata goes into JSON answers and the database.
  const auto message = invalid_input_message(
      [] { read_all_numbers("# hem-frf v1\n# sample: S1\n# operator: J\xE4ger\na\n1\n"); });
  EXPECT_EQ(message, "line 3 is not valid UTF-8 (byte 0xE4 at offset 13; save it as UTF-8)");
}

TEST(CsvReader, InvalidUtf8InAHeaderOrAnIgnoredFieldIsRefused) {
  EXPECT_TRUE(contains(invalid_input_message([] { read_all_numbers("a,\xFF\n1,2\n"); }),
                       "line 1 is not valid UTF-8 (byte 0xFF at offset 2"));
  // The reader never parses the note, but a program reading the file may keep it.
  std::istringstream in("a,note\n1,ok\n2,caf\xE9\n");
  CsvReader reader(in);
  ASSERT_TRUE(reader.next_row());
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reader.next_row(); }),
                       "line 3 is not valid UTF-8 (byte 0xE9 at offset 5"));
  // Overlong forms are not UTF-8 either ("/" as C0 AF).
  EXPECT_TRUE(contains(invalid_input_message([] { read_all_numbers("# x: \xC0\xAF\na\n"); }),
                       "line 1 is not valid UTF-8 (byte 0xC0 at offset 5"));
}

TEST(CsvReader, Utf8MetadataIsKept) {
  std::istringstream in("# operator: J\xC3\xA4ger\na\n1\n");
  CsvReader reader(in);
  EXPECT_EQ(hem::find_metadata(reader.header().metadata, "operator"), "J\xC3\xA4ger");
}

TEST(CsvReader, LongFieldIsQuotedCutOnACharacterBoundary) {
  std::string field = "x";
  for (int i = 0; i < 30; ++i)
    field += "\xC3\xA4";  // 'ä': byte 40 of the field is inside a character
  const auto message = invalid_input_message([&] { read_all_numbers("a\n" + field + "\n"); });
  EXPECT_TRUE(hem::is_valid_utf8(message)) << message;
  EXPECT_TRUE(contains(message, "line 2, column 1 (a): '" + field.substr(0, 39) + "...' is not a"));
}

TEST(CsvReader, HeaderOfManyColumnsIsRefusedNamingTheLine) {
  // 160k columns (1.1 MB of header): the duplicate check compared each name with all before it,
  // 50 s of CPU; now the header is refused at once.
  const std::string header = numbered_columns(160000);
  const auto message = invalid_input_message([&] { read_all_numbers("# x\n" + header + "\n"); });
  EXPECT_EQ(message, "line 2 (header row): 160000 columns; at most 1000 are allowed");
}

TEST(CsvReader, ColumnLimitIsInclusiveAndAnOption) {
  const std::string header = numbered_columns(1000);
  std::istringstream in(header + "\n");
  EXPECT_EQ(CsvReader(in).header().columns.size(), 1000u);
  EXPECT_EQ(invalid_input_message([] { read_all_numbers("a,b,c,d\n", {.max_columns = 3}); }),
            "line 1 (header row): 4 columns; at most 3 are allowed");
}

TEST(CsvReader, DuplicateAmongManyColumnsNamesTheFirstRepeat) {
  const std::string header = numbered_columns(998);
  const auto message = invalid_input_message([&] { read_all_numbers(header + ",c7,c0\n"); });
  EXPECT_TRUE(contains(message, "line 1, column 999 (c7): duplicate column name (also column 8)"));
}

TEST(CsvReader, TruncatedRowNamesTheFirstMissingColumn) {
  const auto message = invalid_input_message([] { read_all_numbers("a,b,c\n1,2,3\n1,2\n"); });
  EXPECT_TRUE(contains(message, "line 3, column 3 (c): missing value"));
}

TEST(CsvReader, ExtraFieldIsAnError) {
  const auto message = invalid_input_message([] { read_all_numbers("a,b\n1,2\n1,2,3\n"); });
  EXPECT_TRUE(contains(message, "line 3, column 3 (no column): extra field '3'"));
}

TEST(CsvReader, EmptyInputHasNoHeader) {
  const auto message = invalid_input_message([] { read_all_numbers(""); });
  EXPECT_TRUE(contains(message, "line 1, column 1 (): the input is empty"));
}

TEST(CsvReader, CommentsOnlyHaveNoHeader) {
  const auto message = invalid_input_message([] { read_all_numbers("# hem-frf v1\n# a: b\n"); });
  EXPECT_TRUE(contains(message, "line 3, column 1 (): no header row"));
}

TEST(CsvReader, DuplicateColumnNameIsAnError) {
  const auto message = invalid_input_message([] { read_all_numbers("# x\na,b,a\n1,2,3\n"); });
  EXPECT_TRUE(contains(message, "line 2, column 3 (a): duplicate column name (also column 1)"));
}

TEST(CsvReader, EmptyColumnNameIsAnError) {
  const auto message = invalid_input_message([] { read_all_numbers("a,,b\n1,2,3\n"); });
  EXPECT_TRUE(contains(message, "line 1, column 2 (): empty column name"));
}

TEST(CsvReader, MissingRequiredColumnNamesTheHeaderLine) {
  std::istringstream in("# c\n# d: e\ntime_s,displacement_mm\n");
  CsvReader reader(in);
  const auto message = invalid_input_message([&] { (void)reader.require_column("force_n"); });
  EXPECT_TRUE(contains(message, "line 3 (header row): missing column 'force_n'"));
  EXPECT_EQ(reader.require_column("displacement_mm"), 1u);
}

TEST(CsvReader, CommentAfterTheHeaderIsAnError) {
  const auto message = invalid_input_message([] { read_all_numbers("a\n1\n# late\n2\n"); });
  EXPECT_TRUE(contains(message, "line 3: a comment line after the header row"));
}

TEST(CsvReader, SizeLimitAcceptsExactlyTheLimitAndRefusesOneByteMore) {
  const std::string text = "a,b\n1,2\n3,4\n";  // 12 bytes
  EXPECT_NO_THROW(read_all_numbers(text, {.max_bytes = text.size(), .chunk_bytes = 4}));
  const auto message =
      invalid_input_message([&] { read_all_numbers(text + "5,6\n", {.max_bytes = 14}); });
  EXPECT_TRUE(contains(message, "line 4, column 2 (b): the input is larger than the limit of 14"));
  const auto in_header =
      invalid_input_message([&] { read_all_numbers("# long comment\na,b\n", {.max_bytes = 5}); });
  EXPECT_TRUE(contains(in_header, "line 1, column 1 (no column): the input is larger"));
}

TEST(CsvReader, RowsLongerThanTheChunkGrowTheBuffer) {
  std::string header, row;
  for (int i = 0; i < 100; ++i) {
    if (i > 0) {
      header += ',';
      row += ',';
    }
    header.append("c").append(std::to_string(i));
    row.append(std::to_string(i)).append(".5");
  }
  std::istringstream in(header + "\n" + row + "\n" + row + "\n");
  CsvReader reader(in, {.chunk_bytes = 16});
  ASSERT_EQ(reader.header().columns.size(), 100u);
  for (int r = 0; r < 2; ++r) {
    ASSERT_TRUE(reader.next_row());
    EXPECT_EQ(reader.number(99), 99.5);
    EXPECT_EQ(reader.number(0), 0.5);
  }
  EXPECT_FALSE(reader.next_row());
}

// An endless CSV: a header, then rows "i,i" forever. A reader that loaded the whole input
// first would never return; the bytes pulled show the reader holds about one chunk.
class EndlessCsv : public std::streambuf {
 public:
  std::size_t bytes_served = 0;

 protected:
  int_type underflow() override {
    line_ = next_++ == 0 ? std::string("a,b\n") : std::to_string(next_) + ",1\n";
    bytes_served += line_.size();
    setg(line_.data(), line_.data(), line_.data() + line_.size());
    return traits_type::to_int_type(line_.front());
  }

 private:
  std::string line_;
  long next_ = 0;
};

TEST(CsvReader, StreamsWithoutReadingTheWholeInput) {
  EndlessCsv source;
  std::istream in(&source);
  CsvReader reader(in, {.chunk_bytes = 4096});
  for (int i = 0; i < 10000; ++i)
    ASSERT_TRUE(reader.next_row());
  EXPECT_EQ(reader.number(0), 10001.0);
  // 10000 rows are about 70 kB; the reader is at most one 4 kB chunk ahead.
  EXPECT_LE(source.bytes_served, 70000u + 4096u);
}

TEST(CsvFormatDetection, ColumnsDecide) {
  const std::vector<std::string> timeseries = {"frequency_hz", "amplitude_mm", "time_s", "force_n",
                                               "displacement_mm"};
  const std::vector<std::string> parts = {"amplitude_mm", "frequency_hz", "k_n_per_mm",
                                          "k2_n_per_mm"};
  const std::vector<std::string> polar = {"amplitude_mm", "frequency_hz", "modulus_n_per_mm",
                                          "loss_angle_deg"};
  EXPECT_EQ(hem::detect_csv_format(timeseries), CsvFormat::timeseries);
  EXPECT_EQ(hem::detect_csv_format(timeseries, "hem-frf v1"), CsvFormat::timeseries);
  EXPECT_EQ(hem::detect_csv_format(parts), CsvFormat::frf);
  EXPECT_EQ(hem::detect_csv_format(polar), CsvFormat::frf);
}

TEST(CsvFormatDetection, FirstCommentLineDecidesWhereColumnsDoNot) {
  const std::vector<std::string> unknown = {"amplitude_mm", "frequency_hz"};
  EXPECT_EQ(hem::detect_csv_format(unknown, "hem-timeseries v1"), CsvFormat::timeseries);
  EXPECT_EQ(hem::detect_csv_format(unknown, "hem-frf v1"), CsvFormat::frf);
  EXPECT_FALSE(hem::detect_csv_format(unknown, "something else"));
  EXPECT_FALSE(hem::detect_csv_format(unknown));

  std::istringstream in("# hem-frf v1\namplitude_mm,frequency_hz,thd\n");
  EXPECT_EQ(hem::detect_csv_format(CsvReader(in).header()), CsvFormat::frf);
}

}  // namespace
