// Recorded position streams: CSV with a header and halsampler's table, and every defect
// refused with the file, row and value.
#include "nurbs_io/position_stream.hpp"

#include <gtest/gtest.h>

namespace {

using nurbs_io::parse_position_stream;
using nurbs_io::StreamFormat;

std::string error_of(const std::string& text, const StreamFormat& format = {}) {
  try {
    (void)parse_position_stream(text, "s.csv", format);
  } catch (const nurbs_io::StreamError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PositionStream, CsvWithAHeaderGivesSamplesAndThePeriodFromT) {
  const auto s =
      parse_position_stream("t,x,y,z,line,extra\n0,1,2,3,7,a\n0.001,1.5,2,3,7,b\r\n0.002,2,2.5,3,8,c\n", "s.csv", {});
  ASSERT_EQ(s.samples.size(), 3u);
  EXPECT_DOUBLE_EQ(s.period_s, 0.001);
  EXPECT_TRUE(s.has_time);
  EXPECT_TRUE(s.has_line);
  EXPECT_EQ(s.samples[1].x, 1.5);
  EXPECT_EQ(s.samples[2].y, 2.5);
  EXPECT_EQ(*s.samples[2].line, 8);
}

// LF, CR LF and a lone CR each end a line, and a UTF-8 byte order mark before the header is no
// part of its first column's name (once "0 samples" and "no period").
TEST(PositionStream, EveryLineEndingReads) {
  for (const std::string eol : {"\n", "\r\n", "\r"}) {
    const std::string text = "\xEF\xBB\xBFt,x,y" + eol + "0,1,2" + eol + "0.001,1.5,2" + eol + "0.002,2,2.5" + eol;
    const auto s = parse_position_stream(text, "s.csv", {});
    ASSERT_EQ(s.samples.size(), 3u) << "line ending " << eol.size();
    EXPECT_DOUBLE_EQ(s.period_s, 0.001);
    EXPECT_EQ(s.samples[2].y, 2.5);
  }
  EXPECT_EQ(error_of("t,x,y\r0,1,2\r0.001,x,2\r0.002,2,2\r"), "s.csv:3: column x: 'x' is not a finite number");
}

TEST(PositionStream, HalsamplersTableIsReadThroughAColumnMap) {
  // halsampler -t: a sample number, then the pins in the order the sampler was configured.
  StreamFormat f{{"tag", "x", "y", "z", "v", "line", "type"}, 0.001};
  const auto s = parse_position_stream(
      "0 10.000000 0.000000 0.000000 0.0 12 2\n"
      "1 10.010000 0.002000 0.000000 1.0 12 2\n",
      "h.txt", f);
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_EQ(s.samples[1].x, 10.01);
  EXPECT_EQ(*s.samples[0].line, 12);
  EXPECT_FALSE(s.has_time);
  EXPECT_EQ(s.period_s, 0.001);
  // A 2-D stream: z is 0.
  const auto planar = parse_position_stream("x,y\n0,0\n1,1\n", "p.csv", {{}, 0.002});
  EXPECT_EQ(planar.samples[1].z, 0.0);
}

TEST(PositionStream, MicrometreColumnsAreReadAsMillimetres) {
  // ci/linuxcnc scales the positions to um in HAL: halsampler's 6 decimals are then picometres.
  StreamFormat f{{"tag", "x_um", "y_um", "z", "line"}, 0.001};
  const auto s = parse_position_stream("0 10000.414213 -2500.5 1.5 7\n1 10001.000001 0 1.5 7\n", "h.txt", f);
  EXPECT_DOUBLE_EQ(s.samples[0].x, 10.000414213);
  EXPECT_DOUBLE_EQ(s.samples[0].y, -2.5005);
  EXPECT_EQ(s.samples[0].z, 1.5);  // mm: the unit is per column
  EXPECT_DOUBLE_EQ(s.samples[1].x, 10.001000001);
  EXPECT_NE(error_of("x_um,x\n1,2\n3,4\n", {{}, 0.001}).find("names column 'x' twice"), std::string::npos);
}

TEST(PositionStream, ATimeColumnThatNeverAdvancesGivesNoPeriodAndIsRefused) {
  // Every t equal makes the mean step, the period, 0: refused, not divided by.
  EXPECT_EQ(error_of("t,x,y,z,line\n0,10,0,0,7\n0.0,10.0016,0.0036,0,8\n"),
            "s.csv:3: t does not advance (from 0 s to 0 s over the stream): no period");
  EXPECT_NE(error_of("t,x,y\n5,0,0\n4,1,1\n"), "no error");
}

TEST(PositionStream, EveryDefectNamesTheFileRowAndValue) {
  EXPECT_EQ(error_of("t,x,y\n0,1,2\n0.001,abc,2\n"), "s.csv:3: column x: 'abc' is not a finite number");
  EXPECT_EQ(error_of("t,x,y\n0,1,2\n0.001,nan,2\n"), "s.csv:3: column x: 'nan' is not a finite number");
  EXPECT_EQ(error_of("t,x,y\n0,1,2\n0.001,1\n"), "s.csv:3: 2 fields where the header names 3");
  EXPECT_EQ(error_of("t,x,z\n0,1,2\n"),
            "s.csv:1: the header has no x and y columns (it needs x, y; z, t, line optional; x_um, y_um, z_um for "
            "micrometres)");
  EXPECT_EQ(error_of("x,y,x\n0,1,2\n"), "s.csv:1: the header names column 'x' twice");
  EXPECT_EQ(error_of("t,x,y\n0,1,2\n"), "s.csv: 1 samples: a stream needs at least 2");
  EXPECT_EQ(error_of("x,y\n0,1\n1,2\n"), "s.csv: no period: give --period S or a t column");
  EXPECT_EQ(error_of("x,y,line\n0,1,2.5\n1,2,3\n", {{}, 0.001}), "s.csv:2: column line: '2.5' is not a whole number");
  // A t that is not uniform: the first bad row, and against --period when given.
  EXPECT_EQ(error_of("t,x,y\n0,0,0\n0.001,1,0\n0.0025,2,0\n0.003,3,0\n"),
            "s.csv:4: t steps by 0.0015 s from the row before, not the period 0.001 s (the mean step of t, within "
            "0.1 %)");
  EXPECT_EQ(error_of("t,x,y\n0,0,0\n0.001,1,0\n", {{}, 0.00025}),
            "s.csv:3: t steps by 0.001 s from the row before, not the period 0.00025 s (--period, within 0.1 %)");
  EXPECT_EQ(error_of("t,x,y\n0,0,0\n-0.001,1,0\n0.001,2,0\n").rfind("s.csv:3: t steps by -0.001 s", 0), 0u);
  EXPECT_EQ(error_of("1 2\n3 4\n", {{"tag", "x", "y"}, 0.001}), "s.csv:1: 2 fields where --columns names 3");
  EXPECT_EQ(error_of("1 2\n3 4\n", {{"tag", "v"}, 0.001}),
            "s.csv: --columns has no x and y columns (it needs x, y; z, t, line optional; x_um, y_um, z_um for "
            "micrometres)");
  EXPECT_EQ(error_of("x,y\n0,1\n1,2\n", {{}, -1.0}), "s.csv: --period must be a finite number > 0 s");
}

TEST(PositionStream, AMissingFileOrADirectoryIsRefusedWithTheReason) {
  try {
    (void)nurbs_io::read_position_stream("/nonexistent/stream.csv", {});
    FAIL();
  } catch (const nurbs_io::StreamError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/stream.csv: cannot open the stream (No such file or directory)");
  }
  EXPECT_THROW((void)nurbs_io::read_position_stream("/tmp", {}), nurbs_io::StreamError);
}

}  // namespace
