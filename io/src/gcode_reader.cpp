// G-code programs' feed moves: lines G1, arcs and helices G2/G3 (I J K or R, P turns) and the
// NURBS blocks Fanuc G06.2, LinuxCNC G6.2 and G5.2 ... G5.3, each a segment with its line, F
// and the path control in force (G61, G61.1, G64 P).
//
// The reader keeps the modal state a controller keeps while it reads a program: units
// (G20 inch / G21 mm), distance mode (G90 / G91), arc centre mode (G90.1 / G91.1), plane
// (G17-G19), path control, the current position and the motion mode (group 01). Rapids (G0)
// move the position and are no segment. Everything else a program says (spindle, coolant,
// tool, G05 P10000 high-speed mode) does not change the path and is skipped; the program ends at
// M2, M30 or a closing '%', and nothing after it is read. A G code the reader does not know, and
// what it cannot represent (G91 inside a NURBS block, rotary or auxiliary axes, offsets,
// rotation and scaling, canned cycles, cutter compensation, M98 subprograms, O-words and
// parameters), is refused with file:line and the word; nothing is guessed (LinuxCNC's own
// interpreter reads those: --interpreter rs274).

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "nurbs/curve_error.hpp"
#include "nurbs/limits.hpp"
#include "nurbs_io/exact_moves.hpp"
#include "nurbs_io/toolpath.hpp"

namespace nurbs_io {
namespace {

struct Word {
  char letter;
  double value;
  std::string text;  // as written, for messages
};

struct Block {
  std::size_t line = 0;
  std::vector<Word> words;
  const Word* find(char letter) const {
    for (const auto& w : words)
      if (w.letter == letter) return &w;
    return nullptr;
  }
  int count(char letter) const {
    int n = 0;
    for (const auto& w : words) n += w.letter == letter;
    return n;
  }
};

class Reader {
 public:
  Reader(const std::string& text, const std::string& path) : text_(text), path_(path) {}

  Toolpath read() {
    Toolpath out;
    out.path = path_;
    out.format = ToolpathFormat::kGcode;
    std::size_t start = 0, line = 0;
    while (start <= text_.size()) {
      // A line ends at LF, CR LF or a lone CR (old Mac and some controllers' files).
      std::size_t end = text_.find_first_of("\r\n", start);
      if (end == std::string::npos) end = text_.size();
      const std::size_t next = end + (text_.compare(end, 2, "\r\n") == 0 ? 2 : 1);
      ++line;
      // A block is a few dozen words; a longer line is not G-code (and would cost memory).
      if (end - start > kMaxLine) fail(line, "line longer than " + std::to_string(kMaxLine) + " characters");
      const std::string raw = text_.substr(start, end - start);
      // '%' before the first block opens the program; another one ends it (RS-274NGC, Fanuc).
      if (percent_line(raw)) {
        if (opened_ || read_any_) break;
        opened_ = true;
      } else {
        Block b = tokenize(raw, line);
        read_any_ = read_any_ || !b.words.empty();
        process(b, out);
        if (ends_program(b)) break;  // M2 or M30: nothing after it is read
      }
      if (end == text_.size()) break;
      start = next;
    }
    if (mode_ == Mode::kG62) {
      fail(nurbs_line_, "G6.2: the program ends inside the NURBS block (" + std::to_string(trailing_.size()) + " of " +
                            std::to_string(order_) + " trailing knot blocks)");
    }
    if (mode_ == Mode::kG52) fail(nurbs_line_, "G5.2: the program ends before G5.3");
    if (out.segments.empty()) fail(line, "no feed move (G1, G2, G3, G5.2, G6.2 or G06.2) in the program");
    if (out.segments.size() > 1)
      for (std::size_t i = 0; i < out.segments.size(); ++i)
        out.segments[i].data.name = stem() + "-" + std::to_string(i + 1);
    else
      out.segments[0].data.name = stem();
    return out;
  }

 private:
  enum class Mode { kOther, kG62, kG52 };

  /// A line that is '%' (spaces and a comment after it aside).
  static bool percent_line(const std::string& raw) {
    const std::size_t first = raw.find_first_not_of(" \t");
    return first != std::string::npos && raw[first] == '%';
  }

  /// M2 or M30 in the block: the program's end (its other words still act, as a controller's do);
  /// M98 and M99 are refused (a subprogram call or return the reader does not follow).
  bool ends_program(const Block& b) const {
    bool end = false;
    for (const auto& w : b.words) {
      if (w.letter != 'M') continue;
      if (w.value == 98 || w.value == 99)
        fail(b.line, w.text + ": a subprogram " + (w.value == 98 ? "call" : "return") +
                         ", which the suite's reader does not follow (LinuxCNC's O-word subroutines: read the "
                         "program with --interpreter rs274)");
      end = end || w.value == 2 || w.value == 30;
    }
    return end;
  }

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw CurveFileError(path_ + ":" + std::to_string(line) + ": " + what);
  }

  std::string stem() const {
    const std::string s = path_stem(path_);
    return s.empty() ? "gcode" : s;
  }

  // One line into words: comments in ( ) and after ; removed, case folded, spaces
  // allowed anywhere (RS-274), '%' and block-delete '/' and line numbers N skipped.
  Block tokenize(const std::string& raw, std::size_t line) const {
    Block b;
    b.line = line;
    std::string s;
    s.reserve(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const char c = raw[i];
      if (c == ';') break;
      if (c == '(') {
        const auto close = raw.find(')', i);
        if (close == std::string::npos) fail(line, "comment '(' without ')'");
        i = close;
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r' || c == '%') continue;
      if (c == '/' && s.empty()) continue;
      if (c == '#' || c == '[')
        fail(line,
             std::string("'") + c +
                 "': parameters and expressions are LinuxCNC's dialect: read the program with --interpreter rs274");
      s.push_back(c);
    }
    std::size_t i = 0;
    while (i < s.size()) {
      const unsigned char c = static_cast<unsigned char>(s[i]);
      if (!std::isalpha(c)) {
        const std::string shown = std::isprint(c) ? std::string(1, static_cast<char>(c)) : "byte " + std::to_string(c);
        fail(line, "unexpected character '" + shown + "' (a word is a letter and a number)");
      }
      const char letter = static_cast<char>(std::toupper(c));
      if (letter == 'O') {  // o100 sub, o<name> call: a number or name, then a keyword (Fanuc's O1234 is a number)
        std::size_t j = i + 1;
        while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
        const bool named = j == i + 1 && j < s.size() && s[j] != '.';
        if (named || (j > i + 1 && j < s.size() && std::isalpha(static_cast<unsigned char>(s[j]))))
          fail(line, "O-word '" + s.substr(i, 16) +
                         "': subroutines and loops are LinuxCNC's dialect: read the program with --interpreter rs274");
      }
      if (!known_word(letter)) {
        const bool exponent = letter == 'E' && i > 0 && std::isdigit(static_cast<unsigned char>(s[i - 1]));
        fail(line, std::string("unknown word '") + letter + "'" +
                       (exponent ? " (G-code has no exponent notation: write 150, not 1.5E2)" : ""));
      }
      std::size_t j = i + 1;
      while (j < s.size() &&
             (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.' || s[j] == '+' || s[j] == '-'))
        ++j;
      const std::string number = s.substr(i + 1, j - i - 1);
      if (number.empty()) fail(line, std::string("word '") + letter + "' has no number");
      if (number.size() > 40)
        fail(line, std::string("word '") + letter + "': number '" + number.substr(0, 40) + "...' too long");
      char* end = nullptr;
      const double v = std::strtod(number.c_str(), &end);
      if (end != number.c_str() + number.size() || !std::isfinite(v))
        fail(line, std::string("word '") + letter + number + "': '" + number + "' is not a number");
      if (letter != 'N') b.words.push_back({letter, v, std::string(1, letter) + number});
      i = j;
    }
    return b;
  }

  /// The RS-274 word letters (A-D, F-Z but E, and O for program numbers): E is no word of
  /// RS-274NGC or Fanuc milling, so "X1.5E2" is refused rather than read as X1.5.
  static bool known_word(char letter) { return letter >= 'A' && letter <= 'Z' && letter != 'E'; }

  double length(double v) const { return v * (inch_ ? 25.4 : 1.0); }

  // The group-01 code of the block (G0 G1 G2 G3 G5.2 G6.2), if any; the other G codes
  // change the modal state here.
  std::optional<double> motion_of(const Block& b) {
    std::optional<double> motion;
    for (const auto& w : b.words) {
      if (w.letter != 'G') continue;
      const double g = g_code(w, b.line);
      if (g == 17 || g == 18 || g == 19)
        plane_ = static_cast<int>(g);
      else if (g == 20)
        inch_ = true;
      else if (g == 21)
        inch_ = false;
      else if (g == 90)
        incremental_ = false;
      else if (g == 90.1)
        centre_absolute_ = true;
      else if (g == 91.1)
        centre_absolute_ = false;
      else if (g == 61)
        path_control_ = {PathMode::kExactPath, std::nullopt};
      else if (g == 61.1)
        path_control_ = {PathMode::kExactStop, std::nullopt};
      else if (g == 64)
        path_control_ = {PathMode::kBlend, blend_tolerance(b, 'P'), blend_tolerance(b, 'Q')};
      else if (const char* why = unsupported(g, b))
        fail(b.line, w.text + ": " + why +
                         ": the suite's reader does not expand it; read the program with --interpreter rs274");
      else if (g == 91) {
        if (mode_ != Mode::kOther) fail(b.line, "G91 (incremental) inside a NURBS block is not supported");
        incremental_ = true;
      } else if (g == 0 || g == 1 || g == 2 || g == 3 || g == 5.2 || g == 6.2 || g == 5.3) {
        if (motion) fail(b.line, "two motion codes in one block (" + w.text + ")");
        motion = g;
      } else if (!path_neutral(g)) {
        fail(b.line, w.text +
                         ": a G code the suite's reader does not know (LinuxCNC's interpreter may: read the "
                         "program with --interpreter rs274)");
      }
    }
    return motion;
  }

  /// A G word's code: a whole number or one decimal (G61.1), as written; G2.96 is no code, not G3.
  double g_code(const Word& w, std::size_t line) const {
    const std::size_t dot = w.text.find('.');
    if (dot != std::string::npos) {
      const std::string fraction = w.text.substr(dot + 1);
      const std::size_t last = fraction.find_last_not_of('0');
      if (last != std::string::npos && last > 0)
        fail(line, w.text + ": not a G code (codes have at most one decimal, as G61.1)");
    }
    if (!(w.value >= 0)) fail(line, w.text + ": not a G code");
    return std::round(w.value * 10.0) / 10.0;
  }

  /// G codes that leave the path as the reader reads it: dwell, Fanuc's G05 P high-speed mode,
  /// the cancels (cutter compensation, tool length, scaling, mirroring, rotation, canned
  /// cycles), G54, feed per minute, spindle speed modes and canned-cycle return levels.
  static bool path_neutral(double g) {
    for (double n : {4.0, 5.0, 40.0, 49.0, 50.0, 50.1, 54.0, 69.0, 80.0, 94.0, 96.0, 97.0, 98.0, 99.0})
      if (g == n) return true;
    return false;
  }

  /// G64's P or Q, mm (no P: blend as fast as the machine can, LinuxCNC's G64 without P; no Q: P's).
  std::optional<double> blend_tolerance(const Block& b, char letter) const {
    const Word* p = b.find(letter);
    if (!p) return std::nullopt;
    if (!(p->value >= 0))
      fail(b.line, "word '" + p->text + "': G64's tolerance " + std::string(1, letter) + " must be >= 0");
    return length(p->value);
  }

  /// G codes that change the path in ways the reader does not follow, with what they are.
  static const char* unsupported(double g, const Block& b) {
    if (g == 10 || g == 52 || g == 92 || g == 92.1 || g == 92.2 || g == 92.3) return "coordinate offsets";
    if ((g >= 54 && g <= 59.3) && g != 54) return "a work coordinate system other than G54";
    if (g == 28 || g == 30) return "a move to a stored position";
    if (g == 33 || g == 33.1 || g == 76) return "spindle-synchronized motion";
    if (g >= 38 && g < 39) return "probing";
    if (g == 41 || g == 42 || g == 41.1 || g == 42.1) return "cutter compensation";
    if (g == 73 || (g >= 81 && g <= 89)) return "a canned cycle";
    if (g == 93) return "inverse-time feed";
    if ((g == 5 && b.find('Q')) || g == 5.1) return "a cubic or quadratic spline";  // G05 P10000: Fanuc's HPCC
    if (g == 7 || g == 8) return "lathe diameter mode";
    if (g == 43 || g == 43.1 || g == 43.2) return "a tool length offset";
    if (g == 68 || g == 68.1 || g == 68.2) return "a coordinate rotation";
    if (g == 51 || g == 51.1) return "scaling or mirroring";
    if (g == 15 || g == 16) return "polar coordinates";
    if (g == 53) return "a move in machine coordinates";
    if (g == 95) return "feed per revolution";
    return nullptr;
  }

  void refuse_unsupported_axes(const Block& b) const {
    for (const auto& w : b.words)
      if (w.letter == 'A' || w.letter == 'B' || w.letter == 'C' || w.letter == 'U' || w.letter == 'V' ||
          w.letter == 'W')
        fail(b.line, "axis word '" + w.text + "' (rotary or auxiliary axis) is not supported");
  }

  /// F is modal: mm/min (G21) or inch/min (G20), kept as mm/s for the blocks that follow.
  void modal_feed(const Block& b) {
    if (b.count('F') > 1) fail(b.line, "word 'F' twice in one block");
    if (const Word* f = b.find('F'); f && f->value > 0) feed_mm_s_ = length(f->value) / 60.0;  // F0: none
  }

  void move_to(const Block& b) {
    double* axes[3] = {&x_, &y_, &z_};
    const char letters[3] = {'X', 'Y', 'Z'};
    for (int a = 0; a < 3; ++a)
      if (const Word* w = b.find(letters[a])) *axes[a] = incremental_ ? *axes[a] + length(w->value) : length(w->value);
  }

  void process(const Block& b, Toolpath& out) {
    if (b.words.empty()) return;
    refuse_unsupported_axes(b);
    modal_feed(b);
    const auto motion = motion_of(b);
    if (mode_ == Mode::kG62) {
      if (motion && *motion != 6.2) {
        fail(b.line, "G6.2: " + std::string(b.find('G') ? "motion code" : "block") + " ends the NURBS block after " +
                         std::to_string(trailing_.size()) + " of " + std::to_string(order_) + " trailing knot blocks");
      }
      g62_block(b, out);
      return;
    }
    if (mode_ == Mode::kG52) {
      if (motion && *motion == 5.3) {
        finish_g52(b, out);
        return;
      }
      if (motion) fail(b.line, "G5.2: a motion code before G5.3 ends the spline");
      g52_point(b);
      return;
    }
    if (motion && *motion == 6.2) {
      start_g62(b);
      return;
    }
    if (motion && *motion == 5.2) {
      start_g52(b);
      return;
    }
    if (motion && *motion == 5.3) fail(b.line, "G5.3 without G5.2");
    if (motion) motion_mode_ = *motion;
    const bool arc = motion_mode_ == 2 || motion_mode_ == 3;
    if (b.find('K') && !arc && !b.find('G') && motion_mode_ != 6.2 && !b.find('X') && !b.find('Y') && !b.find('Z'))
      fail(b.line, "word '" + b.find('K')->text + "': a knot outside a NURBS block");
    const bool axis_words = b.find('X') || b.find('Y') || b.find('Z');
    if (motion_mode_ == 1 && axis_words)
      line_block(b, out);
    else if (arc && (axis_words || (motion && (b.find('I') || b.find('J') || b.find('K') || b.find('R')))))
      arc_block(b, out);
    else
      move_to(b);
  }

  // --- G1, G2, G3: a segment each, from the position before the block to the one after it.
  void line_block(const Block& b, Toolpath& out) {
    for (char c : {'X', 'Y', 'Z'})
      if (b.count(c) > 1) fail(b.line, std::string("word '") + c + "' twice in one block");
    const nurbs::Vec3<double> from(x_, y_, z_);
    move_to(b);
    const nurbs::Vec3<double> to(x_, y_, z_);
    if (from.x == to.x && from.y == to.y && from.z == to.z) return;  // a controller does nothing
    add_move(out, line_move(from, to), MoveKind::kLine, b.line, "G1 line", 0);
  }

  void arc_block(const Block& b, Toolpath& out) {
    const char* code = motion_mode_ == 3 ? "G3" : "G2";
    for (char c : {'X', 'Y', 'Z', 'I', 'J', 'K', 'R', 'P'})
      if (b.count(c) > 1) fail(b.line, std::string("word '") + c + "' twice in one block");
    // No axis word: a full circle from here, as LinuxCNC's interpreter reads "G2 I5 J0".
    // The plane's axes: G17 X Y (offsets I J), G18 Z X (K I), G19 Y Z (J K).
    const ArcPlane plane = plane_ == 18 ? ArcPlane::kZX : plane_ == 19 ? ArcPlane::kYZ : ArcPlane::kXY;
    const char* const offsets = plane_ == 18 ? "KI" : plane_ == 19 ? "JK" : "IJ";
    const char normal_offset = plane_ == 18 ? 'J' : plane_ == 19 ? 'I' : 'K';
    if (const Word* w = b.find(normal_offset))
      fail(b.line, "word '" + w->text + "': an arc in G" + std::to_string(plane_) + " takes " + offsets[0] + " and " +
                       offsets[1]);
    int extra_turns = 0;
    if (const Word* p = b.find('P')) {
      if (p->value != std::floor(p->value) || p->value < 1 || p->value > 10000)
        fail(b.line, "word '" + p->text + "': the number of turns P must be an integer from 1 to 10000");
      extra_turns = static_cast<int>(p->value) - 1;
    }
    const nurbs::Vec3<double> from(x_, y_, z_);
    move_to(b);
    const nurbs::Vec3<double> to(x_, y_, z_);
    const int ia = plane_ == 18 ? 2 : plane_ == 19 ? 1 : 0, ib = plane_ == 18 ? 0 : plane_ == 19 ? 2 : 1;
    const auto coord = [](const nurbs::Vec3<double>& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; };
    double ca = 0, cb = 0;
    const Word* r = b.find('R');
    if (r) {
      if (b.find(offsets[0]) || b.find(offsets[1]))
        fail(b.line, std::string(code) + ": both R and a centre offset (" + offsets[0] + ", " + offsets[1] + ")");
      // R: the centre on the chord's bisector; R > 0 the shorter way round, R < 0 the longer.
      const double ra = length(r->value), da = coord(to, ia) - coord(from, ia), db = coord(to, ib) - coord(from, ib);
      const double chord = std::hypot(da, db), half = chord / 2;
      if (!(chord > 0))
        fail(b.line, "word '" + r->text + "': " + code + " in R form ends at its start (a full circle needs " +
                         offsets[0] + " and " + offsets[1] + ")");
      if (std::abs(ra) < half - kArcRadiusToleranceMm)
        fail(b.line, "word '" + r->text + "': radius " + format_mm(std::abs(ra)) +
                         " is too small for the chord to the end (half of it " + format_mm(half) + ")");
      const double off = std::sqrt(std::max(0.0, ra * ra - half * half));
      const double side = (motion_mode_ == 3 ? 1.0 : -1.0) * (ra > 0 ? 1.0 : -1.0);  // left of the chord: +
      ca = coord(from, ia) + da / 2 - side * off * db / chord;
      cb = coord(from, ib) + db / 2 + side * off * da / chord;
    } else {
      const Word* oa = b.find(offsets[0]);
      const Word* ob = b.find(offsets[1]);
      if (!oa && !ob)
        fail(b.line, std::string(code) + " without a centre (" + offsets[0] + ", " + offsets[1] + " or R)");
      const double va = oa ? length(oa->value) : 0, vb = ob ? length(ob->value) : 0;
      ca = centre_absolute_ ? (oa ? va : coord(from, ia)) : coord(from, ia) + va;
      cb = centre_absolute_ ? (ob ? vb : coord(from, ib)) : coord(from, ib) + vb;
    }
    nurbs::Vec3<double> centre = from;
    (ia == 0 ? centre.x : ia == 1 ? centre.y : centre.z) = ca;
    (ib == 0 ? centre.x : ib == 1 ? centre.y : centre.z) = cb;
    try {
      const ArcGeometry arc = arc_geometry(from, to, centre, plane, motion_mode_ == 3, extra_turns);
      char what[96];
      if (arc.rise_mm == 0) {
        std::snprintf(what, sizeof what, "%s arc, R %.6g mm, %.6g deg", code, arc.radius_mm,
                      std::abs(arc.sweep_rad) * 180 / 3.14159265358979323846);
        add_move(out, arc_move(arc), MoveKind::kArc, b.line, what, 0);
        out.segments.back().arc = arc;
      } else {
        std::snprintf(what, sizeof what, "%s helix, R %.6g mm, %.6g deg, rise %.6g mm", code, arc.radius_mm,
                      std::abs(arc.sweep_rad) * 180 / 3.14159265358979323846, arc.rise_mm);
        HelixFit fit = helix_move(arc);
        add_move(out, std::move(fit.data), MoveKind::kHelix, b.line, what, fit.distance_bound_mm);
        out.segments.back().arc = arc;
      }
    } catch (const MoveError& e) {
      fail(b.line, std::string(code) + ": " + e.what());
    }
  }

  static std::string format_mm(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g mm", v);
    return buf;
  }

  void add_move(Toolpath& out, CurveData d, MoveKind kind, std::size_t line, const char* what, double fit_distance) {
    if (out.segments.size() >= kMaxSegments) fail(line, "more than " + std::to_string(kMaxSegments) + " moves");
    path_points_ += d.control_points.size();
    if (path_points_ > kMaxPathControlPoints)
      fail(line, "the program's moves need more than " + std::to_string(kMaxPathControlPoints) + " control points");
    d.source = path_ + ":" + std::to_string(line) + " (" + what + ")";
    // The next move starts where this one ends (its programmed end).
    const nurbs::Vec3<double> end = d.control_points.back();
    x_ = end.x, y_ = end.y, z_ = end.z;
    try {
      out.segments.push_back(move_segment(path_, std::move(d), kind, line, feed_mm_s_, path_control_, fit_distance));
    } catch (const nurbs::CurveError& e) {
      fail(line, std::string(what) + ": " + e.what());
    }
  }

  // --- G6.2 / G06.2 (Fanuc and LinuxCNC share the code and the layout: the first block
  // holds the order P and the first control point with its knot, every further control
  // point comes with its knot, then `order` blocks of a knot alone).
  void start_g62(const Block& b) {
    if (incremental_) fail(b.line, "G6.2 under G91 (incremental) is not supported");
    order_ = 4;
    if (const Word* p = b.find('P')) {
      if (p->value != std::floor(p->value) || p->value < 2 || p->value > nurbs::kMaxDegree + 1)
        fail(b.line,
             "word '" + p->text + "': order must be an integer from 2 to " + std::to_string(nurbs::kMaxDegree + 1));
      order_ = static_cast<int>(p->value);
    }
    mode_ = Mode::kG62;
    motion_mode_ = 6.2;
    nurbs_line_ = b.line;
    knots_.clear();
    points_.clear();
    weights_.clear();
    trailing_.clear();
    if (!b.find('K')) fail(b.line, "G6.2: the first block has no knot K");
    g62_point(b);
  }

  double knot(const Word& k, std::size_t line) {
    if (!knots_.empty() && k.value < knots_.back())
      fail(line, "word '" + k.text + "': knot decreases (previous knot " + std::to_string(knots_.back()) + ")");
    return k.value;
  }

  void g62_point(const Block& b) {
    for (char c : {'K', 'R', 'X', 'Y', 'Z'})
      if (b.count(c) > 1) fail(b.line, std::string("word '") + c + "' twice in one block");
    const Word* k = b.find('K');
    if (!k) fail(b.line, "G6.2: control point without its knot K");
    if (points_.size() >= kMaxControlPoints)
      fail(b.line, "more than " + std::to_string(kMaxControlPoints) + " control points");
    knots_.push_back(knot(*k, b.line));
    if (const Word* x = b.find('X')) x_ = length(x->value);
    if (const Word* y = b.find('Y')) y_ = length(y->value);
    if (const Word* z = b.find('Z')) z_ = length(z->value);
    double w = 1.0;
    if (const Word* r = b.find('R')) {
      if (!(r->value > 0)) fail(b.line, "word '" + r->text + "': weight must be > 0");
      w = r->value;
    }
    points_.emplace_back(x_, y_, z_);
    weights_.push_back(w);
  }

  void g62_block(const Block& b, Toolpath& out) {
    const bool has_point = b.find('X') || b.find('Y') || b.find('Z') || b.find('R');
    const Word* k = b.find('K');
    if (!k) fail(b.line, "G6.2: block without a knot K inside the NURBS block");
    if (has_point) {
      if (!trailing_.empty()) fail(b.line, "G6.2: control point after the trailing knot blocks");
      g62_point(b);
      return;
    }
    if (b.count('K') > 1) fail(b.line, "word 'K' twice in one block");
    trailing_.push_back(knot(*k, b.line));
    knots_.push_back(k->value);
    if (static_cast<int>(trailing_.size()) < order_) return;
    // The block is complete: knots = points + order, clamped at both ends.
    const auto n = points_.size();
    if (n < static_cast<std::size_t>(order_))
      fail(nurbs_line_,
           "G6.2: " + std::to_string(n) + " control points, fewer than the order " + std::to_string(order_));
    for (int i = 1; i < order_; ++i) {
      if (knots_[static_cast<std::size_t>(i)] != knots_[0])
        fail(nurbs_line_, "G6.2: the first " + std::to_string(order_) + " knots differ (knot " + std::to_string(i + 1) +
                              " is " + std::to_string(knots_[static_cast<std::size_t>(i)]) + ", knot 1 is " +
                              std::to_string(knots_[0]) + ")");
      if (trailing_[static_cast<std::size_t>(i)] != trailing_[0])
        fail(b.line, "G6.2: the last " + std::to_string(order_) + " knots differ");
    }
    add_segment(out, order_ - 1, "G6.2", b.line);
    mode_ = Mode::kOther;
    motion_mode_ = 0;  // a knot block after the last one is an error, not a no-op
  }

  // --- G5.2 ... G5.3 (LinuxCNC): no knots; the current position is the first control point.
  void start_g52(const Block& b) {
    if (incremental_) fail(b.line, "G5.2 under G91 (incremental) is not supported");
    if (plane_ != 17)
      fail(b.line, "G5.2 in plane G" + std::to_string(plane_) + ": LinuxCNC reads G5.2 in the XY plane (G17) only");
    for (char c : {'X', 'Y', 'P', 'L'})
      if (b.count(c) > 1) fail(b.line, std::string("word '") + c + "' twice in one block");
    if (b.find('Z')) fail(b.line, "G5.2: word '" + b.find('Z')->text + "': the spline lies in the XY plane");
    mode_ = Mode::kG52;
    motion_mode_ = 5.2;
    nurbs_line_ = b.line;
    points_.clear();
    weights_.clear();
    knots_.clear();
    order_ = 3;
    if (const Word* l = b.find('L')) {
      if (l->value != std::floor(l->value) || l->value > nurbs::kMaxDegree + 1)
        fail(b.line, "word '" + l->text + "': order must be an integer up to " + std::to_string(nurbs::kMaxDegree + 1));
      if (l->value > 3) order_ = static_cast<int>(l->value);
    }
    const bool has_xy = b.find('X') || b.find('Y');
    const Word* p = b.find('P');
    double w0 = 1.0;
    if (!has_xy && p) w0 = weight(*p, b.line);
    points_.emplace_back(x_, y_, z_);
    weights_.push_back(w0);
    if (has_xy) g52_point(b);
  }

  double weight(const Word& p, std::size_t line) const {
    if (!(p.value > 0)) fail(line, "word '" + p.text + "': weight must be > 0");
    return p.value;
  }

  void g52_point(const Block& b) {
    for (const auto& w : b.words)
      if (w.letter != 'X' && w.letter != 'Y' && w.letter != 'P' && w.letter != 'L' && w.letter != 'G' &&
          w.letter != 'F')
        fail(b.line, "G5.2: word '" + w.text + "' in a control-point block (X, Y, P only)");
    if (points_.size() >= kMaxControlPoints)
      fail(b.line, "more than " + std::to_string(kMaxControlPoints) + " control points");
    if (const Word* x = b.find('X')) x_ = length(x->value);
    if (const Word* y = b.find('Y')) y_ = length(y->value);
    const Word* p = b.find('P');
    points_.emplace_back(x_, y_, z_);
    weights_.push_back(p ? weight(*p, b.line) : 1.0);
  }

  void finish_g52(const Block& b, Toolpath& out) {
    const std::size_t count = points_.size();  // n + 1
    if (count < static_cast<std::size_t>(order_))
      fail(b.line,
           "G5.3: " + std::to_string(count) + " control points, fewer than the order " + std::to_string(order_));
    // Uniform clamped: 0 (order times), 1, 2, ..., n - order + 2 (order times).
    const int n = static_cast<int>(count) - 1;
    for (int i = 0; i < order_; ++i) knots_.push_back(0);
    for (int v = 1; v <= n - order_ + 1; ++v) knots_.push_back(v);
    for (int i = 0; i < order_; ++i) knots_.push_back(n - order_ + 2);
    add_segment(out, order_ - 1, "G5.2", b.line);
    mode_ = Mode::kOther;
    motion_mode_ = 5.3;
  }

  void add_segment(Toolpath& out, int degree, const char* what, std::size_t last_line) {
    if (out.segments.size() >= kMaxSegments) fail(nurbs_line_, "more than " + std::to_string(kMaxSegments) + " curves");
    CurveData d;
    d.units = "mm";
    d.degree = degree;
    d.knots = knots_;
    d.control_points = points_;
    d.weights = weights_;
    d.planar = true;
    for (const auto& p : points_) d.planar = d.planar && p.z == points_[0].z && p.z == 0.0;
    d.source = path_ + ":" + std::to_string(nurbs_line_) + " (" + what + ", " + std::to_string(points_.size()) +
               " control points, order " + std::to_string(degree + 1) + ")";
    try {
      nurbs::NurbsCurve<double> curve(d.degree, d.knots, d.control_points, d.weights);
      LoadedCurve seg{path_, std::move(d), std::move(curve), nurbs_line_, last_line, feed_mm_s_};
      seg.path_control = path_control_;
      out.segments.push_back(std::move(seg));
    } catch (const nurbs::CurveError& e) {
      fail(nurbs_line_, std::string(what) + ": " + e.what());
    }
  }

  const std::string& text_;
  const std::string& path_;
  static constexpr std::size_t kMaxLine = 65536;
  bool inch_ = false, incremental_ = false, centre_absolute_ = false;
  std::size_t path_points_ = 0;
  PathControl path_control_;
  int plane_ = 17;
  double x_ = 0, y_ = 0, z_ = 0;
  std::optional<double> feed_mm_s_;
  double motion_mode_ = 0;
  Mode mode_ = Mode::kOther;
  bool opened_ = false;    ///< a '%' line opened the program
  bool read_any_ = false;  ///< a block with words was read
  int order_ = 4;
  std::size_t nurbs_line_ = 0;
  std::vector<double> knots_, weights_, trailing_;
  std::vector<nurbs::Vec3<double>> points_;
};

}  // namespace

Toolpath parse_gcode(const std::string& text, const std::string& path) { return Reader(text, path).read(); }

}  // namespace nurbs_io
