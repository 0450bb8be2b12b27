// The text of the technician's CSV files (store/csv_text.hpp): RFC 4180 cells, the guard against
// a spreadsheet running a cell as a formula, column names, times in UTC.

#include "store/csv_text.hpp"

#include <gtest/gtest.h>

namespace tandem::store {
namespace {

TEST(CsvText, APlainCellIsWrittenAsItIs) {
  EXPECT_EQ(csvCell("arm-raise"), "arm-raise");
  EXPECT_EQ(csvCell("Ana Maria"), "Ana Maria");
  EXPECT_EQ(csvCell(""), "");
}

TEST(CsvText, ACellHoldingACommaAQuoteOrALineBreakIsQuotedWithItsQuotesDoubled) {
  EXPECT_EQ(csvCell("a,b"), "\"a,b\"");
  EXPECT_EQ(csvCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvCell("one\ntwo"), "\"one\ntwo\"");
  EXPECT_EQ(csvCell("one\rtwo"), "\"one\rtwo\"");
}

TEST(CsvText, ACellThatASpreadsheetWouldRunAsAFormulaIsMadeText) {
  EXPECT_EQ(csvCell("=1+1"), "'=1+1");
  EXPECT_EQ(csvCell("+1"), "'+1");
  EXPECT_EQ(csvCell("-1"), "'-1");
  EXPECT_EQ(csvCell("@SUM(A1)"), "'@SUM(A1)");
  EXPECT_EQ(csvCell("=HYPERLINK(\"x\",\"y\")"), "\"'=HYPERLINK(\"\"x\"\",\"\"y\"\")\"");
  EXPECT_EQ(csvCell("a=1"), "a=1") << "only a leading sign is a formula";
}

TEST(CsvText, AColumnNameHasUnderscoresForSpaces) {
  EXPECT_EQ(csvColumnName("left elbow flexion"), "left_elbow_flexion");
  EXPECT_EQ(csvColumnName("spine"), "spine");
}

TEST(CsvText, ATimeIsWrittenInUtcAsTheFormatSays) {
  const std::int64_t unixMs = 1'700'000'000'123;  // 2023-11-14 22:13:20.123 UTC
  EXPECT_EQ(utcText(unixMs, "%Y-%m-%dT%H:%M:%SZ"), "2023-11-14T22:13:20Z");
  EXPECT_EQ(utcText(unixMs, "%Y-%m-%d %H:%M"), "2023-11-14 22:13");
  EXPECT_EQ(utcText(0, "%d %b %Y"), "01 Jan 1970");
}

}  // namespace
}  // namespace tandem::store
