// The one settings reader (forager/json_reader.h) and the one file reader (forager/text_file.h).
#include "forager/json_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "forager/text_file.h"

namespace forager {
namespace {

using nlohmann::json;

TEST(JsonReaderTest, MessagesNameSourcePathAndKey) {
  const json j = json::parse(R"({"rate_hz": 2, "zumo": {"buad": 1}, "name": ""})");
  std::string error;
  {
    JsonReader r(j, "bupimo.json", "", &error);
    double rate = 10;
    EXPECT_FALSE(r.Number("rate_hz", &rate, 5, 60));
    EXPECT_EQ(error, "bupimo.json: rate_hz: expected a number in [5, 60], got 2");
    EXPECT_EQ(rate, 10);  // untouched
    // The first error wins; later calls do nothing.
    std::string name = "kept";
    EXPECT_FALSE(r.String("name", &name));
    EXPECT_EQ(name, "kept");
    EXPECT_EQ(error, "bupimo.json: rate_hz: expected a number in [5, 60], got 2");
    EXPECT_FALSE(r.Finish());
  }
  {
    JsonReader r(j, "", "", &error);
    const json* zumo = r.Object("zumo");
    ASSERT_NE(zumo, nullptr);
    JsonReader z = r.Child(*zumo, "zumo");
    int baud = 0;
    EXPECT_TRUE(z.Int("baud", &baud, 1, 10));
    EXPECT_FALSE(z.Finish());
    EXPECT_EQ(error, "zumo.buad: unknown key (known: baud)");
  }
}

TEST(JsonReaderTest, RangesAndTypes) {
  const json j = json::parse(
      R"({"open": 0, "above": -1, "text": 3, "flag": 1, "int": 2.5, "huge": 18446744073709551615,
          "pick": "c", "list": ["a", "a"], "ints": [1, 99], "obj": [], "fine": 0.25})");
  std::string error;
  auto fails = [&](auto&& read, const std::string& message) {
    JsonReader r(j, "f", "p", &error);
    EXPECT_FALSE(read(r));
    EXPECT_EQ(error, message);
  };
  double d = 0;
  int i = 0;
  bool b = false;
  std::string s;
  std::vector<std::string> strings;
  std::vector<int> ints;
  fails([&](JsonReader& r) { return r.Number("open", &d, 0, 1, true); },
        "f: p.open: expected a number in (0, 1], got 0");
  fails([&](JsonReader& r) { return r.Number("above", &d, 0, INFINITY); },
        "f: p.above: expected a number >= 0, got -1");
  fails([&](JsonReader& r) { return r.String("text", &s); },
        "f: p.text: expected a non-empty string, got 3");
  fails([&](JsonReader& r) { return r.Bool("flag", &b); }, "f: p.flag: expected true or false, got 1");
  fails([&](JsonReader& r) { return r.Int("int", &i, 0, 5); },
        "f: p.int: expected an integer in [0, 5], got 2.5");
  fails([&](JsonReader& r) { return r.Int("huge", &i, 0, 5); },
        "f: p.huge: expected an integer in [0, 5], got 18446744073709551615");
  fails([&](JsonReader& r) { return r.Choice("pick", {"a", "b"}, &i); },
        "f: p.pick: expected one of \"a\", \"b\", got \"c\"");
  fails([&](JsonReader& r) { return r.Strings("list", &strings); },
        "f: p.list[1]: duplicate entry \"a\"");
  fails([&](JsonReader& r) { return r.Ints("ints", &ints, 0, 10); },
        "f: p.ints[1]: expected an integer in [0, 10], got 99");
  fails([&](JsonReader& r) { return r.Object("obj") != nullptr || r.ok(); },
        "f: p.obj: expected an object, got []");
  fails([&](JsonReader& r) { return r.Required("absent"); }, "f: p.absent: required");
  JsonReader r(j, "f", "p", &error);
  EXPECT_TRUE(r.Number("fine", &d, 0, 1));
  EXPECT_EQ(d, 0.25);
  EXPECT_TRUE(r.Number("absent", &d, 0, 1));  // absent: default kept, not an error
  EXPECT_EQ(d, 0.25);
}

TEST(JsonReaderTest, NotJsonAndNotAnObject) {
  json j;
  std::string error;
  EXPECT_FALSE(ParseJsonText("{ nope", "op.json", &j, &error));
  EXPECT_EQ(error.rfind("op.json: not valid JSON: ", 0), 0u) << error;
  ASSERT_TRUE(ParseJsonText("[1]", "op.json", &j, &error));
  JsonReader r(j, "op.json", "", &error);
  EXPECT_FALSE(r.IsObject());
  EXPECT_EQ(error, "op.json: expected an object, got [1]");
}

TEST(JsonReaderTest, NumbersPrintShortest) {
  EXPECT_EQ(JsonNumberText(60), "60");
  EXPECT_EQ(JsonNumberText(0.5), "0.5");
  EXPECT_EQ(JsonNumberText(0.1), "0.1");
  EXPECT_EQ(JsonNumberText(M_PI), "3.141592653589793");
  EXPECT_EQ(JsonNumberText(-INFINITY), "-inf");
}

TEST(TextFileTest, ReadsBytesAndNamesWhatFailed) {
  const std::string path = ::testing::TempDir() + "/forager_text_file_test.txt";
  const std::string bytes("a\0b\r\nc", 6);
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  std::string text, error;
  ASSERT_TRUE(ReadTextFile(path, &text, &error)) << error;
  EXPECT_EQ(text, bytes);
  std::remove(path.c_str());
  EXPECT_FALSE(ReadTextFile(path, &text, &error, "timeline file"));
  EXPECT_EQ(error, "cannot read timeline file '" + path + "': No such file or directory");
  EXPECT_FALSE(ReadTextFile(::testing::TempDir(), &text, &error));
  EXPECT_EQ(error, "cannot read '" + ::testing::TempDir() + "': Is a directory");
}

}  // namespace
}  // namespace forager
