#include <gtest/gtest.h>

#include "fbsched/util/csv.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::util {
namespace {

TEST(Csv, ParsesHeaderRowsCommentsAndNumbers) {
  const CsvTable t = parse_csv("# comment\nid, ra_deg ,dec_deg\n1,10.5,-30\n\n2,20,-40\n", "f.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.column("ra_deg"), 1);
  EXPECT_DOUBLE_EQ(t.number(1, 2), -40.0);
  EXPECT_EQ(t.row_lines[1], 5);
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  try {
    parse_csv("a,b\n1,x\n", "f.csv").number(0, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.csv:2: column 'b': 'x' is not a number");
  }
  EXPECT_THROW(parse_csv("a,b\n1,2,3\n", "f.csv"), Error);
  EXPECT_THROW(parse_csv("a,b\n1,2\n", "f.csv").column("c"), Error);
  EXPECT_THROW(parse_csv("", "f.csv"), Error);
  try {
    read_csv("/nonexistent/fields.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "CSV file '/nonexistent/fields.csv' not found");
  }
}

}  // namespace
}  // namespace fbsched::util
