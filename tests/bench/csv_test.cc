#include "csv.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace fabric::bench {
namespace {

TEST(Csv, EscapesCommasQuotesAndLineBreaks) {
  EXPECT_EQ(CsvEscape("plain"), "plain");
  EXPECT_EQ(CsvEscape("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvEscape("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvEscape("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvEscape("cr\r"), "\"cr\r\"");
  EXPECT_EQ(CsvEscape(""), "");
}

TEST(Csv, RowsStayRectangular) {
  CsvWriter w({"a", "b", "c"});
  w.Row({"1", "x,y"});
  w.Row({"1", "2", "3", "4"});
  EXPECT_EQ(w.text(), "a,b,c\n1,\"x,y\",\n1,2,3\n");
}

TEST(Csv, NonFiniteNumbersAreSpelledOut) {
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(CsvNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(CsvNumber(0.25), "0.25");
  EXPECT_EQ(CsvNumber(1234567.0), "1.23457e+06");
}

}  // namespace
}  // namespace fabric::bench
