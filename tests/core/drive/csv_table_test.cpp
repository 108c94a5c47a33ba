#include <gtest/gtest.h>

#include "common/error.h"
#include "drive/csv_table.h"

using namespace digihead;

TEST(CsvTable, AcceptsBomCrlfAndBlankLines) {
  const CsvTable t = CsvTable::parse("\xEF\xBB\xBF" "frame,lateral\r\n1,0.5\r\n\r\n2,-1.25\r\n", "a.csv");
  ASSERT_EQ(t.header().size(), 2u);
  EXPECT_EQ(t.header()[0], "frame");
  ASSERT_EQ(t.rowCount(), 2u);
  EXPECT_EQ(t.integer(1, 0), 2);
  EXPECT_DOUBLE_EQ(t.number(1, 1), -1.25);
  EXPECT_EQ(t.lineOf(1), 4);
}

TEST(CsvTable, NamesLineAndColumnOfBadCells) {
  const CsvTable t = CsvTable::parse("frame,lateral\n1,0.5\n2,abc\n3,nan\n4,inf\n", "a.csv");
  try {
    t.number(1, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "a.csv: line 3, column 'lateral': not a finite number: 'abc'");
  }
  EXPECT_THROW(t.number(2, 1), InputError);
  EXPECT_THROW(t.number(3, 1), InputError);
  EXPECT_THROW(CsvTable::parse("frame\n1.5\n", "b.csv").integer(0, 0), InputError);
}

TEST(CsvTable, RejectsRaggedRowsAndEmptyFiles) {
  try {
    CsvTable::parse("frame,lateral\n1,2,3\n", "c.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "line 2");
  }
  EXPECT_THROW(CsvTable::parse("", "d.csv"), InputError);
  EXPECT_THROW(CsvTable::parse("frame,lateral\n", "d.csv").requireColumn("vertical"), InputError);
}
