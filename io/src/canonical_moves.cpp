// rs274's canonical moves as a path: each printed call is one line of the listing,
// "   12 N34    STRAIGHT_FEED(1.0000, 2.0000, 0.0000, 0.0000, 0.0000, 0.0000)", its N word
// the program line (interpret_with_rs274 numbers the program) or "N....." where there is none.

#include "nurbs_io/canonical_moves.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "nurbs/curve_error.hpp"
#include "nurbs_io/child_process.hpp"
#include "nurbs_io/exact_moves.hpp"
#include "nurbs_io/read_file.hpp"

namespace nurbs_io {
namespace {

struct Call {
  std::size_t listing_line = 0;
  std::size_t program_line = 0;  ///< 0: no N word
  std::string name;
  std::vector<std::string> args;
};

class CanonReader {
 public:
  explicit CanonReader(const std::string& path) : path_(path) {}

  Toolpath read(const std::string& listing) {
    Toolpath out;
    out.path = path_;
    out.format = ToolpathFormat::kGcode;
    std::istringstream in(listing);
    std::string text;
    std::size_t number = 0;
    while (std::getline(in, text)) {
      ++number;
      Call call;
      if (!parse(text, number, call)) continue;
      apply(call, out);
    }
    if (out.segments.empty()) throw CurveFileError(path_ + ": rs274: no feed move in the program");
    const std::string stem = path_stem(path_).empty() ? "gcode" : path_stem(path_);
    for (std::size_t i = 0; i < out.segments.size(); ++i)
      out.segments[i].data.name = out.segments.size() > 1 ? stem + "-" + std::to_string(i + 1) : stem;
    return out;
  }

 private:
  [[noreturn]] void fail(const Call& c, const std::string& what) const {
    throw CurveFileError(path_ + ":" + (c.program_line ? std::to_string(c.program_line) + ": " : std::string(" ")) +
                         "rs274 " + c.name + ": " + what + " (listing line " + std::to_string(c.listing_line) + ")");
  }

  /// One listing line into its call; false for lines that are no call ("executing", blanks).
  static bool parse(const std::string& text, std::size_t number, Call& call) {
    std::size_t i = text.find_first_not_of(' ');
    if (i == std::string::npos || !std::isdigit(static_cast<unsigned char>(text[i]))) return false;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;  // the call's count
    i = text.find_first_not_of(' ', i);
    if (i == std::string::npos || text[i] != 'N') return false;
    ++i;
    std::size_t line = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && line < (std::size_t{1} << 40))
      line = line * 10 + static_cast<std::size_t>(text[i++] - '0');
    while (i < text.size() && text[i] == '.') ++i;
    i = text.find_first_not_of(' ', i);
    if (i == std::string::npos) return false;
    const std::size_t open = text.find('(', i);
    call.listing_line = number;
    call.program_line = line;
    call.name = text.substr(i, open == std::string::npos ? std::string::npos : open - i);
    while (!call.name.empty() && call.name.back() == ' ') call.name.pop_back();
    if (open != std::string::npos) {
      const std::size_t close = text.rfind(')');
      std::string inside = text.substr(open + 1, close == std::string::npos || close < open ? 0 : close - open - 1);
      std::istringstream args(inside);
      std::string a;
      while (std::getline(args, a, ',')) {
        const auto b = a.find_first_not_of(' '), e = a.find_last_not_of(' ');
        call.args.push_back(b == std::string::npos ? std::string() : a.substr(b, e - b + 1));
      }
    }
    return true;
  }

  double number(const Call& c, std::size_t k) const {
    if (k >= c.args.size()) fail(c, "argument " + std::to_string(k + 1) + " missing");
    const std::string& s = c.args[k];
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
      fail(c, "argument " + std::to_string(k + 1) + " '" + s.substr(0, 40) + "' is not a number");
    return v;
  }

  double length(const Call& c, std::size_t k) const { return number(c, k) * (inch_ ? 25.4 : 1.0); }

  /// A canonical position in machine coordinates: the program's plus the work and G92 offsets
  /// and the tool length (as LinuxCNC's task adds them before motion sees them).
  nurbs::Vec3<double> machine(double x, double y, double z) const {
    return {x + offset_[0], y + offset_[1], z + offset_[2]};
  }

  void apply(const Call& c, Toolpath& out) {
    const std::string& n = c.name;
    if (n == "USE_LENGTH_UNITS") {
      inch_ = !c.args.empty() && c.args[0] == "CANON_UNITS_INCHES";
    } else if (n == "SELECT_PLANE") {
      const std::string p = c.args.empty() ? "" : c.args[0];
      plane_ = p == "CANON_PLANE_XZ" ? ArcPlane::kZX : p == "CANON_PLANE_YZ" ? ArcPlane::kYZ : ArcPlane::kXY;
      if (p != "CANON_PLANE_XY" && p != "CANON_PLANE_XZ" && p != "CANON_PLANE_YZ")
        fail(c, "plane '" + p + "' (the suite measures XY, XZ and YZ arcs)");
    } else if (n == "SET_FEED_RATE") {
      const double f = length(c, 0);
      feed_ = f > 0 ? std::optional<double>(f / 60.0) : std::nullopt;
    } else if (n == "SET_FEED_MODE") {
      if (c.args.size() >= 2 && c.args[1] != "0") fail(c, "inverse-time or per-revolution feed");
    } else if (n == "SET_MOTION_CONTROL_MODE") {
      const std::string m = c.args.empty() ? "" : c.args[0];
      if (m == "CANON_EXACT_STOP")
        control_ = {PathMode::kExactStop, std::nullopt};
      else if (m == "CANON_EXACT_PATH")
        control_ = {PathMode::kExactPath, std::nullopt};
      else {
        const double tol = c.args.size() > 1 ? length(c, 1) : 0;  // 0: G64 without P
        control_ = {PathMode::kBlend, tol > 0 ? std::optional<double>(tol) : std::nullopt, naive_cam_};
      }
    } else if (n == "SET_NAIVECAM_TOLERANCE") {  // G64 Q, printed after the mode
      naive_cam_ = length(c, 0);
      if (control_.mode == PathMode::kBlend) control_.naive_cam_mm = naive_cam_;
    } else if (n == "USE_TOOL_LENGTH_OFFSET") {  // (x y z, a b c, u v w)
      Call xyz = c;
      std::istringstream words(c.args.empty() ? std::string() : c.args[0]);
      xyz.args.clear();
      for (std::string w; words >> w;) xyz.args.push_back(w);
      for (std::size_t a = 0; a < 3; ++a) tool_[a] = length(xyz, a);
      for (std::size_t a = 0; a < 3; ++a) offset_[a] = g5x_[a] + g92_[a] + tool_[a];
    } else if (n == "SET_G5X_OFFSET" || n == "SET_G92_OFFSET") {
      const std::size_t first = n == "SET_G5X_OFFSET" ? 1 : 0;
      auto& o = n == "SET_G5X_OFFSET" ? g5x_ : g92_;
      for (std::size_t a = 0; a < 3; ++a) o[a] = length(c, first + a);
      for (std::size_t a = 0; a < 3; ++a) offset_[a] = g5x_[a] + g92_[a] + tool_[a];
    } else if (n == "SET_XY_ROTATION") {
      if (number(c, 0) != 0) fail(c, "a rotated coordinate system (G10 L2 R) is not supported");
    } else if (n == "STRAIGHT_TRAVERSE") {
      position_ = machine(length(c, 0), length(c, 1), length(c, 2));
      refuse_other_axes(c, 3);
    } else if (n == "STRAIGHT_FEED") {
      refuse_other_axes(c, 3);
      const nurbs::Vec3<double> to = machine(length(c, 0), length(c, 1), length(c, 2));
      if (to.x == position_.x && to.y == position_.y && to.z == position_.z) return;
      add(out, c, line_move(position_, to), MoveKind::kLine, "G1 line", 0);
    } else if (n == "ARC_FEED") {
      arc(c, out);
    } else if (n.find("NURBS") != std::string::npos || n == "SPLINE_FEED") {
      fail(c, "rs274 does not print a NURBS block's control points: read the program with the suite's reader");
    } else if (n == "STRAIGHT_PROBE" || n == "RIGID_TAP" || n == "START_SPEED_FEED_SYNCH") {
      fail(c, "probing and spindle-synchronized motion are not measured");
    }
  }

  void refuse_other_axes(const Call& c, std::size_t from) const {
    for (std::size_t k = from; k < c.args.size(); ++k)
      if (number(c, k) != 0) fail(c, "axis " + std::to_string(k + 1) + " (A B C U V W) moves: not supported");
  }

  // ARC_FEED(first_end, second_end, first_axis, second_axis, rotation, axis_end_point, a, b, c, ...):
  // the plane's two axes as SELECT_PLANE orders them (XY: X Y; XZ: Z X; YZ: Y Z), the
  // centre's, turns signed counterclockwise, and the end along the normal.
  void arc(const Call& c, Toolpath& out) {
    refuse_other_axes(c, 6);
    const double fe = length(c, 0), se = length(c, 1), fc = length(c, 2), sc = length(c, 3), ne = length(c, 5);
    const double rotation = number(c, 4);
    if (rotation == 0 || rotation != std::floor(rotation) || std::abs(rotation) > 10000)
      fail(c, "rotation '" + c.args[4] + "' is no whole number of turns");
    nurbs::Vec3<double> to, centre;
    // Program coordinates: ends and centre get the offsets through machine().
    switch (plane_) {
      case ArcPlane::kXY: to = machine(fe, se, ne), centre = machine(fc, sc, ne); break;
      case ArcPlane::kZX: to = machine(se, ne, fe), centre = machine(sc, ne, fc); break;
      case ArcPlane::kYZ: to = machine(ne, fe, se), centre = machine(ne, fc, sc); break;
    }
    const int extra_turns = static_cast<int>(std::abs(rotation)) - 1;
    try {
      // The listing rounds the centre and the end to half its last decimal each: the radii may differ by that more.
      const double rounding = 4 * 0.5e-4 * (inch_ ? 25.4 : 1.0);
      const ArcGeometry g =
          arc_geometry(position_, to, centre, plane_, rotation > 0, extra_turns, kArcRadiusToleranceMm + rounding);
      if (g.rise_mm == 0) {
        add(out, c, arc_move(g), MoveKind::kArc, "ARC_FEED arc", 0);
        out.segments.back().arc = g;
      } else {
        HelixFit fit = helix_move(g);
        add(out, c, std::move(fit.data), MoveKind::kHelix, "ARC_FEED helix", fit.distance_bound_mm);
        out.segments.back().arc = g;
      }
    } catch (const MoveError& e) {
      fail(c, e.what());
    }
  }

  void add(Toolpath& out, const Call& c, CurveData d, MoveKind kind, const char* what, double fit) {
    if (out.segments.size() >= kMaxSegments) fail(c, "more than " + std::to_string(kMaxSegments) + " moves");
    path_points_ += d.control_points.size();
    if (path_points_ > kMaxPathControlPoints)
      fail(c, "the program's moves need more than " + std::to_string(kMaxPathControlPoints) + " control points");
    d.source = path_ + ":" + std::to_string(c.program_line) + " (" + what + ", by rs274)";
    position_ = d.control_points.back();
    try {
      out.segments.push_back(move_segment(path_, std::move(d), kind, c.program_line, feed_, control_, fit));
    } catch (const nurbs::CurveError& e) {
      fail(c, e.what());
    }
  }

  const std::string& path_;
  bool inch_ = false;
  std::size_t path_points_ = 0;
  ArcPlane plane_ = ArcPlane::kXY;
  std::optional<double> feed_;
  PathControl control_;
  std::optional<double> naive_cam_;  ///< the last SET_NAIVECAM_TOLERANCE, mm
  std::array<double, 3> g5x_{}, g92_{}, tool_{}, offset_{};
  nurbs::Vec3<double> position_{0, 0, 0};
};

/// The program with every line's own N word: "N<line> " before its words (an N the line had is
/// dropped), so rs274's listing names the program line of every call.
std::string numbered(const std::string& text) {
  std::string out;
  out.reserve(text.size() + text.size() / 4);
  std::size_t start = 0, line = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(start, end - start);
    ++line;
    std::size_t i = l.find_first_not_of(" \t");
    if (i != std::string::npos && l[i] != '%') {
      std::string lead;
      if (l[i] == '/') lead = "/", i = l.find_first_not_of(" \t", i + 1);
      if (i != std::string::npos && (l[i] == 'N' || l[i] == 'n')) {
        std::size_t j = i + 1;
        while (j < l.size() && std::isdigit(static_cast<unsigned char>(l[j]))) ++j;
        if (j > i + 1) i = l.find_first_not_of(" \t", j);
      }
      l = lead + "N" + std::to_string(line) + " " + (i == std::string::npos ? std::string() : l.substr(i));
    }
    out += l;
    if (end == text.size()) break;
    out += '\n';
    start = end + 1;
  }
  return out;
}

std::string read_small(const std::string& path, std::size_t limit) {
  std::ifstream in(path, std::ios::binary);
  std::string s(limit, '\0');
  in.read(&s[0], static_cast<std::streamsize>(limit));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

/// The interpreter's complaint (stderr less its "executing" banner) as one line, with the
/// program line the offending block's N word names.
std::string complaint(const std::string& path, const std::string& err) {
  std::istringstream in(err);
  std::string l, message, block;
  while (std::getline(in, l)) {
    if (l == "executing" || l.empty()) continue;
    if (message.empty())
      message = l;
    else if (block.empty())
      block = l;
  }
  std::string where = path + ": ";
  if (block.size() > 1 && block[0] == 'N' && std::isdigit(static_cast<unsigned char>(block[1]))) {
    std::size_t j = 1;
    while (j < block.size() && std::isdigit(static_cast<unsigned char>(block[j]))) ++j;
    where = path + ":" + block.substr(1, j - 1) + ": ";
  }
  return where + "rs274: " + (message.empty() ? "failed without a message" : message.substr(0, 300));
}

}  // namespace

Toolpath parse_canonical_moves(const std::string& listing, const std::string& path) {
  return CanonReader(path).read(listing);
}

Toolpath interpret_with_rs274(const std::string& path) {
  const std::string text = read_file_limited(path, kMaxCurveFileBytes, "the program");
  const char* tmp = std::getenv("TMPDIR");
  std::string folder_template = std::string(tmp && *tmp ? tmp : "/tmp") + "/nurbs-rs274.XXXXXX";
  const char* folder = ::mkdtemp(folder_template.data());
  if (!folder) throw CurveFileError(path + ": rs274: no temporary folder (" + std::strerror(errno) + ")");
  const std::string dir = folder, program = dir + "/program.ngc", listing = dir + "/moves.txt", err = dir + "/err.txt";
  struct Remove {
    std::string dir;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } remove{dir};
  std::ofstream(program, std::ios::binary) << numbered(text);
  // In the program's folder, so that "o<name> call" finds name.ngc beside it; stopped with its
  // group and its folder removed on a signal to the tool (Cli.Rs274EndsWithTheToolOnASignal).
  const std::string cwd = std::filesystem::absolute(path).parent_path().string();
  stop_children_on_signals();
  for (const auto& file : {dir, program, listing, err}) remove_on_signal(file);
  struct Unregister {
    std::vector<std::string> files;
    ~Unregister() {
      for (const auto& f : files) unregister_removal(f);
    }
  } unregister{{dir, program, listing, err}};
  std::optional<ChildProcess> rs274;
  try {
    rs274.emplace(std::vector<std::string>{"rs274", "-g", program, listing}, "", err, cwd);
  } catch (const SpawnError&) {
    throw CurveFileError(path +
                         ": rs274: not found (LinuxCNC's interpreter; ci/install-deps installs linuxcnc-uspace)");
  }
  const auto start = std::chrono::steady_clock::now();
  std::optional<int> status;
  while (!(status = rs274->poll())) {
    struct stat st {};
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string over;
    if (::stat(listing.c_str(), &st) == 0 && static_cast<std::size_t>(st.st_size) > kRs274MaxOutputBytes)
      over = "printed over " + std::to_string(kRs274MaxOutputBytes >> 20) + " MiB of moves";
    else if (elapsed > kRs274TimeLimitS)
      over = "still interpreting after " + std::to_string(static_cast<int>(kRs274TimeLimitS)) + " s";
    if (!over.empty()) {
      rs274->stop();
      throw CurveFileError(path + ": rs274 " + over + " (a loop that does not end?): stopped");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  rs274->stop();  // what it started ends with it
  if (*status != 0) throw CurveFileError(complaint(path, read_small(err, 4096)));
  return parse_canonical_moves(read_file_limited(listing, kRs274MaxOutputBytes, "rs274's listing"), path);
}

}  // namespace nurbs_io
