// The toolpath readers: G-code NURBS blocks (Fanuc G06.2, LinuxCNC G6.2, G5.2/G5.3) and DXF
// splines. Each dialect is read into the curve its controller would cut, and every defect
// is one line naming file:line and the word or group.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "nurbs/evaluate.hpp"
#include "nurbs_io/exact_moves.hpp"
#include "nurbs_io/toolpath.hpp"

#ifndef NURBS_DATA_DIR
#error "NURBS_DATA_DIR must point at data/"
#endif

namespace {

using nurbs_io::CurveFileError;
using nurbs_io::parse_dxf;
using nurbs_io::parse_gcode;

/// A Fanuc G06.2 program written from a curve file's numbers (what a CAM post-processor
/// emits): the test derives its own program instead of depending on sample files.
std::string fanuc_program(const nurbs_io::CurveData& d, bool inch = false) {
  std::ostringstream os;
  os.precision(17);
  const double s = inch ? 1.0 / 25.4 : 1.0;
  os << "%\nO0001 (written by the test)\n" << (inch ? "G20" : "G21") << " G90 G17\n";
  os << "G00 X" << d.control_points[0].x * s << " Y" << d.control_points[0].y * s << "\nG05 P10000\n";
  const int order = d.degree + 1;
  for (std::size_t i = 0; i < d.control_points.size(); ++i) {
    if (i == 0) os << "G06.2 P" << order << " ";
    os << "K" << d.knots[i] << " X" << d.control_points[i].x * s << " Y" << d.control_points[i].y * s << " R"
       << d.weights[i] << (i == 0 ? " F6000" : "") << "\n";
  }
  for (int i = 0; i < order; ++i) os << "K" << d.knots[d.control_points.size() + static_cast<std::size_t>(i)] << "\n";
  os << "G01\nG05 P0\nM30\n%\n";
  return os.str();
}

std::string error_of(const std::string& text, bool dxf = false) {
  try {
    if (dxf)
      parse_dxf(text, "in.dxf");
    else
      parse_gcode(text, "in.nc");
  } catch (const CurveFileError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(dxf ? "in.dxf:" : "in.nc:", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 120);
  return "";
}

TEST(Gcode, FanucProgramOfTheButterflyIsTheButterfly) {
  const auto ref = nurbs_io::load_curve(std::string(NURBS_DATA_DIR) + "/curves/butterfly.json");
  for (bool inch : {false, true}) {
    const auto path = parse_gcode(fanuc_program(ref.data, inch), "fly.nc");
    ASSERT_EQ(path.segments.size(), 1u);
    const auto& d = path.segments[0].data;
    EXPECT_EQ(d.degree, 3);
    EXPECT_EQ(d.knots, ref.data.knots);
    EXPECT_EQ(d.weights, ref.data.weights);
    ASSERT_EQ(d.control_points.size(), ref.data.control_points.size());
    for (std::size_t i = 0; i < d.control_points.size(); ++i) {
      // G20: inches back to mm, within the round trip of 17 digits.
      EXPECT_NEAR(d.control_points[i].x, ref.data.control_points[i].x, inch ? 1e-12 : 0.0);
      EXPECT_NEAR(d.control_points[i].y, ref.data.control_points[i].y, inch ? 1e-12 : 0.0);
    }
    EXPECT_EQ(d.name, "fly");
    EXPECT_NE(d.source.find("fly.nc:6"), std::string::npos) << d.source;
  }
}

TEST(Gcode, LinuxCncG62WithTrailingKnotBlocksAndModalAxes) {
  // Order 3 (degree 2), 4 control points, 7 knots; Y omitted on the third point keeps 1.
  const std::string prog =
      "G21 G90\nG0 X0 Y0 Z0\n"
      "G6.2 X0 Y0 R1 K0 P3 Q1\n"
      "  X1 Y1 R2 K0\n"
      "  X2 R1 K0\n"
      "  X3 Y0 R1 K1\n"
      "G6.2 K2\nG6.2 K2\nG6.2 K2\n"
      "G1 X5 Y5\nM2\n";
  const auto path = parse_gcode(prog, "prog.ngc");
  ASSERT_EQ(path.segments.size(), 2u);  // the NURBS block, then the line G1 from its end
  EXPECT_EQ(path.segments[1].move, nurbs_io::MoveKind::kLine);
  EXPECT_EQ(path.segments[1].data.control_points[0].x, 3.0);
  const auto& d = path.segments[0].data;
  EXPECT_EQ(d.degree, 2);
  EXPECT_EQ(d.knots, (std::vector<double>{0, 0, 0, 1, 2, 2, 2}));
  ASSERT_EQ(d.control_points.size(), 4u);
  EXPECT_EQ(d.control_points[2].y, 1.0);
  EXPECT_EQ(d.weights, (std::vector<double>{1, 2, 1, 1}));
  // The curve ends at its last control point (clamped).
  const auto end = nurbs::point(path.segments[0].curve, 2.0);
  EXPECT_DOUBLE_EQ(end.x, 3.0);
  EXPECT_DOUBLE_EQ(end.y, 0.0);
}

TEST(Gcode, LinuxCncG52FollowsTheInterpretersRules) {
  // Current position (1, 2) is the first control point; the G5.2 block's X/Y the second;
  // L3 -> order 3; 5 control points -> knots 0 0 0 1 2 3 3 3.
  const std::string prog =
      "G21\nG0 X1 Y2\n"
      "G5.2 X3 Y4 P2 L3\n"
      "X5 Y4 P1\nX6 Y2\nX8 Y2 P0.5\n"
      "G5.3\n"
      "G5.2 P3\nX9 Y9\nX10 Y8\nG5.3\n";
  const auto path = parse_gcode(prog, "g5.ngc");
  ASSERT_EQ(path.segments.size(), 2u);
  const auto& a = path.segments[0].data;
  EXPECT_EQ(a.name, "g5-1");
  EXPECT_EQ(a.degree, 2);
  ASSERT_EQ(a.control_points.size(), 5u);
  EXPECT_EQ(a.control_points[0].x, 1.0);
  EXPECT_EQ(a.control_points[0].y, 2.0);
  EXPECT_EQ(a.weights, (std::vector<double>{1, 2, 1, 1, 0.5}));
  EXPECT_EQ(a.knots, (std::vector<double>{0, 0, 0, 1, 2, 3, 3, 3}));
  // Second spline: starts where the first ended; no X/Y on G5.2, so P is the first weight.
  const auto& b = path.segments[1].data;
  ASSERT_EQ(b.control_points.size(), 3u);
  EXPECT_EQ(b.control_points[0].x, 8.0);
  EXPECT_EQ(b.weights[0], 3.0);
  EXPECT_EQ(b.knots, (std::vector<double>{0, 0, 0, 1, 1, 1}));
}

TEST(Gcode, UnitsAndIncrementalMovesBeforeTheBlock) {
  // G91 moves outside the spline move the current position, which G5.2 starts from.
  const auto path = parse_gcode("G20 G91\nG0 X1 Y1\nX1\nG90\nG5.2 X3 Y0\nX4 Y1\nG5.3\n", "u.ngc");
  const auto& d = path.segments[0].data;
  EXPECT_DOUBLE_EQ(d.control_points[0].x, 2 * 25.4);
  EXPECT_DOUBLE_EQ(d.control_points[0].y, 25.4);
  EXPECT_DOUBLE_EQ(d.control_points[1].x, 3 * 25.4);
}

TEST(Gcode, EveryDefectIsOneLineWithFileLineAndWord) {
  const std::string head = "G21 G90\nG0 X0 Y0\n";
  const std::string ok_tail = "K0 X1 Y1\nK0 X2 Y0\nK1 X3 Y1\nK1\nK1\nK1\n";
  auto has = [](const std::string& m, const std::string& part) {
    EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
  };
  // A decreasing knot, with its line and word.
  has(error_of(head + "G06.2 P3 K0 X0 Y0\nK0 X1 Y1\nK0 X2 Y0\nK-1 X3 Y1\nK1\nK1\nK1\n"),
      "in.nc:6: word 'K-1': knot decreases");
  // The program ends before the trailing knots.
  has(error_of(head + "G06.2 P3 K0 X0 Y0\n" + ok_tail.substr(0, 26)),
      "in.nc:3: G6.2: the program ends inside the NURBS block");
  // Another motion code before the trailing knots are complete.
  has(error_of(head + "G06.2 P3 K0 X0 Y0\nK0 X1 Y1\nK0 X2 Y0\nK1 X3 Y1\nK1\nG01 X5\n"), "in.nc:8: G6.2:");
  has(error_of(head + "G06.2 P3 K0 X0 Y0\nK0 X1 Y1 R0\n"), "in.nc:4: word 'R0': weight must be > 0");
  has(error_of(head + "G06.2 P3 K0 X0 Y0\nK0 X1 Y1 R-2\n"), "word 'R-2': weight must be > 0");
  has(error_of(head + "G06.2 P12 K0 X0 Y0\n"), "in.nc:3: word 'P12': order must be an integer from 2 to 10");
  has(error_of(head + "G06.2 P4 K0 X0 Y0\nK0 X1 Y1\nK1\nK1\nK1\nK1\n"), "2 control points, fewer than the order 4");
  has(error_of(head + "G06.2 P3 K0 X0 Y0\nK0 X1.2.3 Y1\n"), "in.nc:4: word 'X1.2.3'");
  has(error_of(head + "G06.2 P3 K0 X0 Y0\nK0 X Y1\n"), "in.nc:4: word 'X' has no number");
  has(error_of(head + "G06.2 P3 K0 X0 Y0\nG91\n"), "in.nc:4: G91 (incremental) inside a NURBS block is not supported");
  has(error_of(head + "G1 X1 A30\n"), "in.nc:3: axis word 'A30' (rotary or auxiliary axis) is not supported");
  has(error_of(head + "G1 X1 (unclosed\n"), "in.nc:3: comment '(' without ')'");
  has(error_of(std::string("G0 X1\n\x01\x02\xff garbage\n", 17)), "in.nc:2: unexpected character");
  has(error_of(head + "G0 X1\n"), "no feed move (G1, G2, G3, G5.2, G6.2 or G06.2)");
  has(error_of(head + "G5.2 X1 Y1\nX2 Y2 Q3\nG5.3\n"), "in.nc:4: G5.2: word 'Q3'");
  has(error_of(head + "G5.2 X1 Y1\nX2 Y2\n"), "in.nc:3: G5.2: the program ends before G5.3");
  has(error_of(head + "G5.2 X1 Y1\nG5.3\n"), "in.nc:4: G5.3: 2 control points, fewer than the order 3");
  has(error_of(head + "K3\n"), "in.nc:3: word 'K3': a knot outside a NURBS block");
  has(error_of(head + "G18\nG5.2 X1 Y1\nX2 Y2\nG5.3\n"), "in.nc:4: G5.2 in plane G18");
  has(error_of(head + std::string(70000, 'X') + "\n"), "in.nc:3: line longer than 65536 characters");
  has(error_of(head + "G06.2 P3 K0 X0 Y0\nK1 X1 Y1\nK1 X2 Y0\nK1 X3 Y1\nK1\nK1\nK1\n"),
      "in.nc:3: G6.2: the first 3 knots differ");
}

TEST(Gcode, LinesArcsAndHelicesAreSegmentsWithTheirLineFeedAndBlend) {
  const std::string prog =
      "G21 G17 G90 G64 P0.01\n"  // 1
      "G0 X0 Y0 Z5\n"            // 2: a rapid moves, no segment
      "G1 Z0 F600\n"             // 3: plunge, 10 mm/s
      "X10\n"                    // 4: modal G1
      "G2 X20 Y0 I5 J0 F1200\n"  // 5: half circle clockwise, centre (15, 0)
      "G3 X30 Y0 R5\n"           // 6: R form, the shorter way, counterclockwise
      "G61\n"                    // 7
      "G2 X30 Y0 I-5 Z-2 P2\n"   // 8: two turns down 2 mm: a helix
      "G18 G91 G1 X1\n"          // 9: incremental
      "G20 G90 G1 X2\n";         // 10: inch
  const auto path = parse_gcode(prog, "p.ngc");
  ASSERT_EQ(path.segments.size(), 7u);
  const auto& s = path.segments;
  EXPECT_EQ(s[0].move, nurbs_io::MoveKind::kLine);
  EXPECT_EQ(s[0].first_line, 3u);
  EXPECT_DOUBLE_EQ(*s[0].feed_mm_s, 10.0);
  ASSERT_TRUE(s[0].path_control.tolerance_mm);
  EXPECT_DOUBLE_EQ(*s[0].path_control.tolerance_mm, 0.01);
  EXPECT_EQ(s[1].first_line, 4u);
  EXPECT_EQ(s[2].move, nurbs_io::MoveKind::kArc);
  EXPECT_DOUBLE_EQ(*s[2].feed_mm_s, 20.0);
  // G2 from (10, 0) about (15, 0) clockwise passes y = +5 halfway.
  const auto mid = nurbs::point(s[2].curve, 0.5 * (s[2].curve.u_begin() + s[2].curve.u_end()));
  EXPECT_NEAR(mid.x, 15.0, 1e-12);
  EXPECT_NEAR(mid.y, 5.0, 1e-12);
  // G3 R5 from (20, 0) to (30, 0): centre (25, 0), counterclockwise passes y = -5.
  const auto mid3 = nurbs::point(s[3].curve, 0.5 * (s[3].curve.u_begin() + s[3].curve.u_end()));
  EXPECT_NEAR(mid3.x, 25.0, 1e-12);
  EXPECT_NEAR(mid3.y, -5.0, 1e-12);
  EXPECT_EQ(s[4].move, nurbs_io::MoveKind::kHelix);
  EXPECT_EQ(s[4].path_control.mode, nurbs_io::PathMode::kExactPath);
  EXPECT_GT(s[4].fit_distance_mm, 0.0);
  EXPECT_LE(s[4].fit_distance_mm, nurbs_io::kHelixFitToleranceMm);
  const auto helix_end = s[4].data.control_points.back();
  EXPECT_NEAR(helix_end.x, 30.0, 1e-12);
  EXPECT_NEAR(helix_end.z, -2.0, 1e-12);
  EXPECT_NE(s[4].data.source.find("p.ngc:8 (G2 helix, R 5 mm, 720 deg, rise -2 mm)"), std::string::npos)
      << s[4].data.source;
  EXPECT_DOUBLE_EQ(s[5].data.control_points.back().x, 31.0);
  EXPECT_DOUBLE_EQ(s[6].data.control_points.back().x, 2 * 25.4);
  EXPECT_EQ(s[6].first_line, 10u);
}

TEST(Gcode, BadMovesAreOneLineWithTheLineNumber) {
  const std::string head = "G21 G90 F600\nG0 X0 Y0\n";
  auto has = [](const std::string& m, const std::string& part) {
    EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
  };
  has(error_of(head + "G2 X10 Y0 I4 J0\n"),
      "in.nc:3: G2: radius to the end 6 mm differs from radius to the start 4 mm");
  has(error_of(head + "G2 X10 Y0 R4\n"), "in.nc:3: word 'R4': radius 4 mm is too small for the chord to the end");
  has(error_of(head + "G3 X10 Y0 I5 K0\n"), "in.nc:3: word 'K0': an arc in G17 takes I and J");
  has(error_of(head + "G18\nG3 X10 I5 J1\n"), "in.nc:4: word 'J1': an arc in G18 takes K and I");
  EXPECT_NE(parse_gcode(head + "G2 I5 J0\n", "in.nc").segments[0].data.source.find("G2 arc, R 5 mm, 360 deg"),
            std::string::npos);  // no axis word: a full circle, as LinuxCNC reads it
  has(error_of(head + "G2 X10 Y0\n"), "in.nc:3: G2 without a centre");
  has(error_of(head + "G2 X10 R5 I5\n"), "in.nc:3: G2: both R and a centre offset");
  has(error_of(head + "G2 X0 Y0 R5\n"), "in.nc:3: word 'R5': G2 in R form ends at its start");
  has(error_of(head + "G2 X10 I5 P0\n"), "in.nc:3: word 'P0': the number of turns P must be an integer");
  has(error_of(head + "G3 X0 Y0 I0 J0\n"), "in.nc:3: G3: the arc's start is its centre (radius 0)");
  has(error_of(head + "G64 P-1\n"), "in.nc:3: word 'P-1': G64's tolerance P must be >= 0");
  has(error_of(head + "G92 X0\n"), "in.nc:3: G92: coordinate offsets: the suite's reader does not expand it");
  has(error_of(head + "G81 X1 Y1 Z-1 R1\n"), "in.nc:3: G81: a canned cycle");
  has(error_of(head + "G41 D1\n"), "in.nc:3: G41: cutter compensation");
  has(error_of(head + "o100 sub\n"), "in.nc:3: O-word 'o100sub': subroutines and loops are LinuxCNC's dialect");
  has(error_of(head + "G1 X#1\n"), "in.nc:3: '#': parameters and expressions are LinuxCNC's dialect");
}

// The program ends at M2, M30 or its closing '%'; M98 is refused, and so is a G code the reader
// does not know or that changes the path in a way it does not follow: nothing is guessed.
TEST(Gcode, TheProgramEndsWhereItSaysAndUnknownCodesAreRefused) {
  const std::string head = "G21 G90 F600\nG0 X0 Y0\nG1 X1\n";
  EXPECT_EQ(parse_gcode(head + "M30\nG1 X2\nG1 X3\n", "in.nc").segments.size(), 1u);
  EXPECT_EQ(parse_gcode(head + "G1 X2 M2\nG1 X3\n", "in.nc").segments.size(), 2u);  // the block's move acts
  EXPECT_EQ(parse_gcode("%\n" + head + "G1 X2\n%\nG1 X3\n", "in.nc").segments.size(), 2u);
  EXPECT_EQ(parse_gcode(head + "%\nG1 X3\n", "in.nc").segments.size(), 1u);  // a % after blocks ends it
  auto has = [](const std::string& m, const std::string& part) {
    EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
  };
  has(error_of(head + "M98 P100\n"), "in.nc:4: M98: a subprogram call, which the suite's reader does not follow");
  has(error_of(head + "G2.96 X2 Y1 R1\n"), "in.nc:4: G2.96: not a G code (codes have at most one decimal");
  has(error_of(head + "G0.96 X2\n"), "in.nc:4: G0.96: not a G code");
  has(error_of(head + "G1.5 X2\n"), "in.nc:4: G1.5: a G code the suite's reader does not know");
  has(error_of(head + "G68 X0 Y0 R45\n"), "in.nc:4: G68: a coordinate rotation");
  has(error_of(head + "G51 X0 Y0 P2\n"), "in.nc:4: G51: scaling or mirroring");
  has(error_of(head + "G43 H1\n"), "in.nc:4: G43: a tool length offset");
  // G01.0 is G1; the cancels change nothing.
  EXPECT_EQ(parse_gcode(head + "G01.0 X2\nG40 G49 G80 G94\n", "in.nc").segments.size(), 2u);
}

const std::string kDxfSpline =
    "0\nSECTION\n2\nENTITIES\n"
    "0\nSPLINE\n8\n0\n70\n12\n71\n2\n72\n7\n73\n4\n"
    "40\n0\n40\n0\n40\n0\n40\n0.5\n40\n1\n40\n1\n40\n1\n"
    "41\n1\n41\n2\n41\n1\n41\n1\n"
    "10\n0\n20\n0\n30\n0\n10\n1\n20\n1\n30\n0\n10\n2\n20\n0\n30\n0\n10\n3\n20\n1\n30\n0\n"
    "0\nENDSEC\n0\nEOF\n";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(Dxf, RationalSplineWithWeights) {
  const auto path = parse_dxf(kDxfSpline, "part.dxf");
  ASSERT_EQ(path.segments.size(), 1u);
  const auto& d = path.segments[0].data;
  EXPECT_EQ(d.name, "part");
  EXPECT_EQ(d.degree, 2);
  EXPECT_EQ(d.knots, (std::vector<double>{0, 0, 0, 0.5, 1, 1, 1}));
  EXPECT_EQ(d.weights, (std::vector<double>{1, 2, 1, 1}));
  EXPECT_EQ(d.control_points[3].x, 3.0);
  // Two splines are a path of two segments; $INSUNITS 1 (inch) scales the points.
  const auto from = kDxfSpline.find("0\nSPLINE"), to = kDxfSpline.find("0\nENDSEC");
  const std::string two = replace(kDxfSpline, "0\nENDSEC", kDxfSpline.substr(from, to - from) + "0\nENDSEC");
  EXPECT_EQ(parse_dxf(two, "two.dxf").segments.size(), 2u);
  const auto inch = parse_dxf("0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n1\n0\nENDSEC\n" + kDxfSpline, "in.dxf");
  EXPECT_DOUBLE_EQ(inch.segments[0].data.control_points[3].x, 3 * 25.4);
}

TEST(Dxf, EveryDefectIsOneLineWithItsPosition) {
  auto has = [](const std::string& m, const std::string& part) {
    EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
  };
  has(error_of(replace(kDxfSpline, "40\n0.5\n", "40\n-0.5\n"), true), "in.dxf:24: knot 3 (group 40): -0.5 decreases");
  has(error_of(replace(kDxfSpline, "41\n2\n", "41\n0\n"), true), "weight 1 (group 41): 0 is not > 0");
  has(error_of(replace(kDxfSpline, "73\n4\n", "73\n5\n"), true),
      "in.dxf:6: SPLINE: control-point count (group 73) 5, but 4");
  has(error_of(replace(kDxfSpline, "72\n7\n", "72\n8\n"), true), "knot count (group 72) 8, but 7");
  has(error_of(replace(kDxfSpline, "71\n2\n", "71\n0\n"), true), "degree (group 71) 0 not between 1 and 9");
  has(error_of(replace(kDxfSpline, "10\n2\n", "10\n2x\n"), true), "control point x (group 10): '2x' is not a number");
  has(error_of(kDxfSpline.substr(0, 60), true), "SPLINE");
  has(error_of("0\nSECTION\n2\nENTITIES\n0\nSPLINE\n71\n3\n74\n4\n11\n0\n21\n0\n0\nEOF\n", true),
      "defined by fit points only");
  has(error_of("AutoCAD Binary DXF\r\n\x1a", true), "binary DXF is not supported");
  has(error_of("0\nSECTION\n2\n", true), "in.dxf:3: truncated");
  has(error_of("zero\nSECTION\n", true), "in.dxf:1: group code 'zero' is not a DXF group code");
  has(error_of("0\nSECTION\n0\nEOF\n", true), "no SPLINE entity");
}

TEST(Dxf, SplinesOfBlockDefinitionsAreNotToolpathSegments) {
  // The same spline as a block definition (BLOCKS) and as a drawn entity (ENTITIES): one segment.
  const auto from = kDxfSpline.find("0\nSPLINE"), to = kDxfSpline.find("0\nENDSEC");
  const std::string block =
      "0\nSECTION\n2\nBLOCKS\n0\nBLOCK\n2\nPART\n" + kDxfSpline.substr(from, to - from) + "0\nENDBLK\n0\nENDSEC\n";
  const auto both = parse_dxf(block + kDxfSpline, "both.dxf");
  ASSERT_EQ(both.segments.size(), 1u);
  EXPECT_EQ(both.segments[0].data.weights, (std::vector<double>{1, 2, 1, 1}));
  // Only in a block definition: refused, saying where the splines are.
  EXPECT_NE(error_of(block + "0\nEOF\n", true).find("no SPLINE entity in the ENTITIES section (1 in block definitions"),
            std::string::npos);
}

TEST(Gcode, ExponentNotationAndUnknownWordsAreRefused) {
  const std::string program = "G21\nG06.2 P4 K0 X0 Y0\nK0 X1.5E2 Y1\n";
  EXPECT_NE(error_of(program).find("in.nc:3: unknown word 'E' (G-code has no exponent notation"), std::string::npos)
      << error_of(program);
}

TEST(Gcode, LoneCarriageReturnsEndLines) {
  const auto& butterfly = nurbs_io::load_curve(std::string(NURBS_DATA_DIR) + "/curves/butterfly.json").data;
  std::string cr = fanuc_program(butterfly);
  for (char& c : cr)
    if (c == '\n') c = '\r';
  const auto path = parse_gcode(cr, "cr.nc");
  ASSERT_EQ(path.segments.size(), 1u);
  EXPECT_EQ(path.segments[0].data.control_points.size(), butterfly.control_points.size());
  EXPECT_NE(error_of("G21\rG06.2 P4 K0 X0 Y0\rK0 X1 Y1 R0\r").find("in.nc:3: word 'R0'"), std::string::npos);
}

TEST(Toolpath, FormatByExtensionOrName) {
  EXPECT_EQ(nurbs_io::format_of_path("a/b.NGC"), nurbs_io::ToolpathFormat::kGcode);
  EXPECT_EQ(nurbs_io::format_of_path("a/b.tap"), nurbs_io::ToolpathFormat::kGcode);
  EXPECT_EQ(nurbs_io::format_of_path("b.dxf"), nurbs_io::ToolpathFormat::kDxf);
  EXPECT_EQ(nurbs_io::format_of_path("b.json"), nurbs_io::ToolpathFormat::kJson);
  EXPECT_FALSE(nurbs_io::format_of_path("a.b/c"));
  EXPECT_EQ(nurbs_io::parse_toolpath_format("gcode"), nurbs_io::ToolpathFormat::kGcode);
  EXPECT_FALSE(nurbs_io::parse_toolpath_format("step"));
  try {
    nurbs_io::load_toolpath("x.step");
    ADD_FAILURE();
  } catch (const CurveFileError& e) {
    EXPECT_NE(std::string(e.what()).find("x.step: unknown file type"), std::string::npos);
  }
  const auto json = nurbs_io::load_toolpath(std::string(NURBS_DATA_DIR) + "/curves/circle-r10.json");
  EXPECT_EQ(json.segments.size(), 1u);
}

}  // namespace
