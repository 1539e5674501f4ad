// RFC 4180 cells and records (forager/csv.h): what events.csv's writers and readers share.
#include "forager/csv.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace forager {
namespace {

using Fields = std::vector<std::string>;

// Every record of text, or the first error as "line N: why".
std::vector<Fields> ReadAll(const std::string& text, std::string* error = nullptr) {
  CsvReader reader(text);
  std::vector<Fields> out;
  Fields f;
  std::string why;
  for (;;) {
    const CsvReader::Status s = reader.Next(&f, &why);
    if (s == CsvReader::Status::kEnd) break;
    if (s == CsvReader::Status::kError) {
      if (error != nullptr) *error = "line " + std::to_string(reader.line()) + ": " + why;
      break;
    }
    out.push_back(f);
  }
  return out;
}

TEST(CsvTest, CellsAreQuotedOnlyWhenTheyMustBe) {
  EXPECT_EQ(CsvCell("green"), "green");
  EXPECT_EQ(CsvCell(""), "");
  EXPECT_EQ(CsvCell("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvCell("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvCell("cr\r"), "\"cr\r\"");
}

TEST(CsvTest, QuotedCellsHoldCommasQuotesAndLineBreaks) {
  const std::string text = "a,b\n\"x,1\",\"say \"\"hi\"\"\"\n\"two\nlines\",z\r\nlast,\n";
  std::string error;
  const auto rows = ReadAll(text, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (Fields{"a", "b"}));
  EXPECT_EQ(rows[1], (Fields{"x,1", "say \"hi\""}));
  EXPECT_EQ(rows[2], (Fields{"two\nlines", "z"}));
  EXPECT_EQ(rows[3], (Fields{"last", ""}));
}

TEST(CsvTest, RecordsKnowTheirFirstLine) {
  CsvReader reader("h\n\"a\nb\nc\",1\nnext\n");
  Fields f;
  std::string error;
  ASSERT_EQ(reader.Next(&f, &error), CsvReader::Status::kRecord);
  EXPECT_EQ(reader.line(), 1);
  ASSERT_EQ(reader.Next(&f, &error), CsvReader::Status::kRecord);
  EXPECT_EQ(reader.line(), 2);
  EXPECT_EQ(reader.raw(), "\"a\nb\nc\",1");
  ASSERT_EQ(reader.Next(&f, &error), CsvReader::Status::kRecord);
  EXPECT_EQ(reader.line(), 5);
  EXPECT_EQ(f, (Fields{"next"}));
  EXPECT_TRUE(reader.at_end());
  EXPECT_EQ(reader.Next(&f, &error), CsvReader::Status::kEnd);
}

TEST(CsvTest, MalformedQuotingIsRefusedWithItsLine) {
  std::string error;
  ReadAll("ok\nab\"c\n", &error);
  EXPECT_EQ(error, "line 2: a quote inside an unquoted field");
  ReadAll("ok\n\"ab\"c,d\n", &error);
  EXPECT_EQ(error, "line 2: 'c' after a closing quote");
  ReadAll("ok\n\"open\nstill open\n", &error);
  EXPECT_EQ(error, "line 4: a quoted field opened on line 2 is never closed");
}

TEST(CsvTest, WhatCsvCellWritesReadsBackTheSame) {
  const Fields cells = {"", ",", "\"", "\"\"", "\n", "\r\n", "a\rb", " spaced ", "x,\"y\"\nz"};
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + CsvCell(cells[i]);
  const auto rows = ReadAll(line + "\n");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], cells);
}

}  // namespace
}  // namespace forager
