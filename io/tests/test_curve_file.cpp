// The curve-file reader: every defect is one line naming the file, field, index and value.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "nurbs_io/curve_file.hpp"

namespace {

using nurbs_io::CurveFileError;
using nurbs_io::parse_curve;

const std::string kValid = R"({
 "name": "t", "units": "mm", "degree": 2,
 "knots": [0, 0, 0, 0.5, 1, 1, 1],
 "control_points": [[0, 0], [1, 1], [2, 0], [3, 1]],
 "weights": [1, 2, 1, 1],
 "source": "test"
})";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

/// The message for a text, checked to be one line that starts with the path.
std::string error_for(const std::string& text) {
  try {
    parse_curve(text, "in.json");
  } catch (const CurveFileError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("in.json: ", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 80);
  return "";
}

void expect_message(const std::string& text, const std::string& part) {
  const std::string m = error_for(text);
  EXPECT_NE(m.find(part), std::string::npos) << "message: " << m << "\nexpected to contain: " << part;
}

TEST(CurveFile, ReadsAValidPlanarCurve) {
  const auto c = parse_curve(kValid, "in.json");
  EXPECT_EQ(c.data.name, "t");
  EXPECT_TRUE(c.data.planar);
  EXPECT_EQ(c.data.control_points[1].y, 1.0);
  EXPECT_EQ(c.data.control_points[1].z, 0.0);
  EXPECT_EQ(c.curve.weights()[1], 2.0);
}

TEST(CurveFile, WeightsDefaultToOne) {
  const auto c = parse_curve(replace(kValid, R"("weights": [1, 2, 1, 1],)", ""), "in.json");
  EXPECT_EQ(c.data.weights, std::vector<double>(4, 1.0));
}

TEST(CurveFile, TruncatedJson) { expect_message(kValid.substr(0, 60), "not valid JSON"); }

TEST(CurveFile, GarbageBytes) { expect_message(std::string("\x00\xff\xfe garbage", 12), "not valid JSON"); }

TEST(CurveFile, EmptyFile) { expect_message("", "not valid JSON"); }

TEST(CurveFile, NotAnObject) { expect_message("[1, 2, 3]", "top level"); }

TEST(CurveFile, MissingField) {
  expect_message(replace(kValid, R"("degree": 2,)", ""), "field 'degree': missing");
  expect_message(replace(kValid, R"("knots": [0, 0, 0, 0.5, 1, 1, 1],)", ""), "field 'knots': missing");
  expect_message(replace(kValid, R"("name": "t",)", ""), "field 'name': missing");
}

TEST(CurveFile, WrongTypes) {
  expect_message(replace(kValid, R"("degree": 2)", R"("degree": "2")"),
                 "field 'degree': value \"2\" is not an integer");
  expect_message(replace(kValid, R"("degree": 2)", R"("degree": 2.5)"), "field 'degree': value 2.5");
  expect_message(replace(kValid, "[0, 0, 0, 0.5, 1, 1, 1]", "\"0 0 0\""), "field 'knots'");
  expect_message(replace(kValid, "[0, 0, 0, 0.5, 1, 1, 1]", "[0, 0, 0, \"x\", 1, 1, 1]"),
                 "field 'knots', index 3: value \"x\" is not a number");
  expect_message(replace(kValid, "[2, 0]", "[2, null]"), "field 'control_points', index 2: value null is not a number");
  expect_message(replace(kValid, R"("name": "t")", R"("name": 7)"), "field 'name'");
}

TEST(CurveFile, PointShapes) {
  expect_message(replace(kValid, "[2, 0]", "[2, 0, 0, 0]"), "field 'control_points', index 2: value [2,0,0,0]");
  expect_message(replace(kValid, "[2, 0]", "[2, 0, 5]"), "index 2: value [2,0,5] has 3 coordinates, point 0 has 2");
  expect_message(replace(kValid, "[2, 0]", "7"), "field 'control_points', index 2");
}

TEST(CurveFile, NonFiniteNumbers) {
  // JSON has no NaN; an overflowing literal must not become an infinite knot silently.
  // (The JSON reader stops at the literal, before any field is known: the value is named.)
  expect_message(replace(kValid, "0.5", "1e999"), "number overflow parsing '1e999'");
  expect_message(replace(kValid, "0.5", "NaN"), "not valid JSON");
}

TEST(CurveFile, AnUnknownFieldIsRefusedWithTheNearestKnownOne) {
  expect_message(replace(kValid, R"("weights")", R"("weigths")"),
                 "field \"weigths\": not a curve file's field (the nearest is 'weights'");
  expect_message(replace(kValid, R"("source": "test")", R"("source": "test", "controlpoints": [])"),
                 "the nearest is 'control_points'");
  expect_message(replace(kValid, R"("source": "test")", R"("source": "test", "": 1)"), "field \"\": not a curve");
}

TEST(CurveFile, UnitsMustBeMillimetres) {
  expect_message(replace(kValid, R"("units": "mm")", R"("units": "inch")"), "field 'units': value \"inch\"");
}

TEST(CurveFile, CurveRulesNameFieldIndexAndValue) {
  expect_message(replace(kValid, "[0, 0, 0, 0.5, 1, 1, 1]", "[0, 0, 0, 0.5, 0.4, 1, 1]"),
                 "field 'knots', index 4, value 0.4: knots must not decrease (previous knot is 0.5)");
  expect_message(replace(kValid, "[1, 2, 1, 1]", "[1, 2, -1, 1]"), "field 'weights', index 2, value -1");
  expect_message(replace(kValid, "[1, 2, 1, 1]", "[1, 2, 0, 1]"), "field 'weights', index 2, value 0");
  expect_message(replace(kValid, "[1, 2, 1, 1]", "[1, 2, 1]"), "field 'weights'");
  expect_message(replace(kValid, "[0, 0, 0, 0.5, 1, 1, 1]", "[0, 0, 0, 1, 1, 1]"), "field 'knots'");
  expect_message(replace(kValid, R"("degree": 2)", R"("degree": 0)"), "field 'degree': value 0");
  expect_message(replace(kValid, R"("degree": 2)", R"("degree": 99)"), "field 'degree': value 99");
}

TEST(CurveFile, HugeArraysAreRefused) {
  std::string big = "[0";
  big.reserve(3 * (nurbs_io::kMaxControlPoints + 100));
  for (std::size_t i = 0; i < nurbs_io::kMaxControlPoints + 100; ++i) big += ",0";
  big += "]";
  expect_message(replace(kValid, "[0, 0, 0, 0.5, 1, 1, 1]", big), "exceed the limit");
}

TEST(CurveFile, MissingAndOversizedFiles) {
  try {
    nurbs_io::load_curve("/nonexistent/dir/curve.json");
    ADD_FAILURE();
  } catch (const CurveFileError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/dir/curve.json: cannot open the curve file (No such file or directory)");
  }
  const std::string path = ::testing::TempDir() + "oversized_curve.json";
  {
    std::ofstream f(path, std::ios::binary);
    f.seekp(static_cast<std::streamoff>(nurbs_io::kMaxCurveFileBytes) + 10);
    f.put('}');
  }
  try {
    nurbs_io::load_curve(path);
    ADD_FAILURE();
  } catch (const CurveFileError& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the limit"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  // A directory or a FIFO is no curve file (a FIFO would block the reader for ever).
  try {
    nurbs_io::load_curve(::testing::TempDir());
    ADD_FAILURE();
  } catch (const CurveFileError& e) {
    EXPECT_EQ(std::string(e.what()), ::testing::TempDir() + ": the curve file is not a regular file");
  }
}

TEST(CurveFile, DeepNestingIsRefusedWhileParsing) {
  // 10^5 levels in 200 KB: walking such a value (to print it) would overflow the stack.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  expect_message(deep, "JSON nested deeper than 64 levels");
  expect_message("{\"name\": " + std::string(70, '[') + std::string(70, ']') + "}", "nested deeper than 64");
}

TEST(CurveFile, MessagesShowValuesCutShortAndBytesThatAreNotUtf8Replaced) {
  std::string big = "[0";
  for (int i = 0; i < 10000; ++i) big += ",1";
  expect_message(replace(kValid, "[0, 0, 0, 0.5, 1, 1, 1]", "{\"a\": " + big + "]}"),
                 "field 'knots': value an object of 1 entries is not an array");
  // A number literal too long for a double: the parser's message quotes it, cut short.
  try {
    parse_curve(replace(kValid, "0.5", std::string(20000, '1')), "in.json");
    ADD_FAILURE();
  } catch (const CurveFileError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u);
  }
  const std::string latin1 = replace(kValid, "\"units\": \"mm\"", "\"units\": \"m\xe4\"");
  try {
    parse_curve(latin1, "in.json");
    ADD_FAILURE();
  } catch (const CurveFileError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
}

TEST(CurveFile, WriteThenReadIsExact) {
  auto c = parse_curve(kValid, "in.json");
  c.data.knots[3] = 0.1 + 0.2;  // a value that needs all 17 digits
  c.data.control_points[2].x = 1.0 / 3.0;
  const auto back = parse_curve(nurbs_io::curve_to_json(c.data), "out.json");
  EXPECT_EQ(back.data.knots, c.data.knots);
  EXPECT_EQ(back.data.control_points[2].x, 1.0 / 3.0);
  EXPECT_EQ(back.data.weights, c.data.weights);
  EXPECT_TRUE(back.data.planar);
}

}  // namespace
