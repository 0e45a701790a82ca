#include "core/io/csv_table.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

TEST(CsvTableTest, ParsesNumbersByColumnName) {
  const auto t = CsvTable::Parse("x,y, rcs\r\n1.5,-2,3e1\n\n0,0.25,-7\n", "t.csv");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->rows(), 2u);
  const auto rcs = t->Column("rcs");
  ASSERT_TRUE(rcs.ok());
  EXPECT_DOUBLE_EQ(t->at(0, *rcs), 30.0);
  EXPECT_DOUBLE_EQ(t->at(1, 1), 0.25);
  EXPECT_DOUBLE_EQ(t->at(0, 0), 1.5);
}

TEST(CsvTableTest, ErrorsNameTheLineAndTheColumn) {
  auto bad_cell = CsvTable::Parse("x,y\n1,2\n3,abc\n", "t.csv");
  ASSERT_FALSE(bad_cell.ok());
  EXPECT_NE(bad_cell.status().message().find("t.csv:3: column 'y': 'abc'"), std::string::npos)
      << bad_cell.status().message();
  auto short_row = CsvTable::Parse("x,y\n1\n", "t.csv");
  ASSERT_FALSE(short_row.ok());
  EXPECT_NE(short_row.status().message().find("t.csv:2: 1 cells, the header has 2"), std::string::npos);
  EXPECT_FALSE(CsvTable::Parse("x,y\n1,nan\n", "t.csv").ok());
  EXPECT_FALSE(CsvTable::Parse("x,x\n1,2\n", "t.csv").ok());
  EXPECT_FALSE(CsvTable::Parse("", "t.csv").ok());
  const auto t = CsvTable::Parse("x,y\n", "t.csv");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->rows(), 0u);
  const auto missing = t->Column("z");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("no column 'z'"), std::string::npos);
}

TEST(CsvTableTest, MissingFileIsNotFound) {
  EXPECT_EQ(CsvTable::Read("/nonexistent/x.csv").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace fleetslam
