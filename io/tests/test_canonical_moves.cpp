// rs274's canonical-move listing as a path (canonical_moves.hpp): a listing rs274 printed for a
// program of a plunge, an arc, a helix and an inch line, and listings that cannot be a path.
#include <gtest/gtest.h>

#include <string>

#include "nurbs_io/canonical_moves.hpp"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_io/exact_moves.hpp"

namespace {

// rs274 -g on "G21 G17 G90 G64 P0.02 / G0 X0 Y0 Z1 / F600 / G1 Z0 / G3 X10 Y0 R5 /
// G2 X10 Y0 I-5 J0 Z-1 / G20 G1 X1 / M2", numbered N1 ... N8 as interpret_with_rs274 numbers it.
const std::string kListing =
    "    1 N..... USE_LENGTH_UNITS(CANON_UNITS_MM)\n"
    "    2 N..... SET_G5X_OFFSET(1, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000)\n"
    "    3 N..... SET_G92_OFFSET(0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000)\n"
    "    7 N1     SELECT_PLANE(CANON_PLANE_XY)\n"
    "    9 N1     SET_MOTION_CONTROL_MODE(CANON_CONTINUOUS, 0.020000)\n"
    "   11 N2     STRAIGHT_TRAVERSE(0.0000, 0.0000, 1.0000, 0.0000, 0.0000, 0.0000)\n"
    "   12 N3     SET_FEED_RATE(600.0000)\n"
    "   13 N4     STRAIGHT_FEED(0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000)\n"
    "   14 N5     ARC_FEED(10.0000, 0.0000, 5.0000, 0.0000, 1, 0.0000, 0.0000, 0.0000, 0.0000)\n"
    "   15 N6     ARC_FEED(10.0000, 0.0000, 5.0000, 0.0000, -1, -1.0000, 0.0000, 0.0000, 0.0000)\n"
    "   16 N7     USE_LENGTH_UNITS(CANON_UNITS_INCHES)\n"
    "   17 N7     STRAIGHT_FEED(1.0000, 0.0000, -0.0394, 0.0000, 0.0000, 0.0000)\n"
    "   24 N8     PROGRAM_END()\n";

TEST(Canonical, TheListingsMovesAreThePathWithTheirLines) {
  const auto path = nurbs_io::parse_canonical_moves(kListing, "l.ngc");
  ASSERT_EQ(path.segments.size(), 4u);
  const auto& s = path.segments;
  EXPECT_EQ(s[0].move, nurbs_io::MoveKind::kLine);
  EXPECT_EQ(s[0].first_line, 4u);
  EXPECT_EQ(s[0].data.control_points[0].z, 1.0);  // from where the rapid left it
  EXPECT_DOUBLE_EQ(*s[0].feed_mm_s, 10.0);
  ASSERT_TRUE(s[0].path_control.tolerance_mm);
  EXPECT_DOUBLE_EQ(*s[0].path_control.tolerance_mm, 0.02);
  // ARC_FEED rotation 1: counterclockwise, a half turn about (5, 0) from (0, 0): through y = -5.
  EXPECT_EQ(s[1].move, nurbs_io::MoveKind::kArc);
  EXPECT_EQ(s[1].first_line, 5u);
  const auto& arc = s[1].data;
  EXPECT_EQ(arc.control_points.size(), 5u);  // two quarter pieces
  EXPECT_NEAR(arc.control_points[2].y, -5.0, 1e-12);
  // Rotation -1 with the normal end -1: a clockwise helix down 1 mm.
  EXPECT_EQ(s[2].move, nurbs_io::MoveKind::kHelix);
  EXPECT_EQ(s[2].data.control_points.back().z, -1.0);
  EXPECT_LE(s[2].fit_distance_mm, nurbs_io::kHelixFitToleranceMm);
  // Inches: 1 inch in X; Z as the listing rounds it (-0.0394 inch).
  EXPECT_DOUBLE_EQ(s[3].data.control_points.back().x, 25.4);
  EXPECT_DOUBLE_EQ(s[3].data.control_points.back().z, -0.0394 * 25.4);
  EXPECT_EQ(s[3].first_line, 7u);
}

TEST(Canonical, AListingThatIsNoPathIsOneLineWithTheProgramLine) {
  auto error_of = [](const std::string& listing) {
    try {
      nurbs_io::parse_canonical_moves(listing, "p.ngc");
    } catch (const nurbs_io::CurveFileError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "accepted: " << listing;
    return std::string();
  };
  const std::string head = "    1 N1     SET_FEED_RATE(600.0000)\n";
  EXPECT_NE(error_of(head + "    2 N9     STRAIGHT_FEED(1.0000, 0.0000, 0.0000, 5.0000, 0.0000, 0.0000)\n")
                .find("p.ngc:9: rs274 STRAIGHT_FEED: axis 4 (A B C U V W) moves: not supported (listing line 2)"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    2 N3     STRAIGHT_FEED(1.0000, x, 0.0000)\n")
                .find("p.ngc:3: rs274 STRAIGHT_FEED: "
                      "argument 2 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    2 N4     ARC_FEED(10.0000, 0.0000, 3.0000, 0.0000, 1, 0.0000)\n")
                .find("p.ngc:4: rs274 ARC_FEED: radius to the end 7 mm differs from radius to the start 3 mm"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    2 N5     saicanon NURBS_G6_FEED_(4, ...)\n").find("control points"),
            std::string::npos);
  EXPECT_NE(error_of(head).find("p.ngc: rs274: no feed move in the program"), std::string::npos);
}

}  // namespace
