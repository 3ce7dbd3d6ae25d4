#include "nurbs_verify/stream_match.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "nurbs_verify/foot_point.hpp"
#include "nurbs_verify/program_figures.hpp"

namespace nurbs_verify {
namespace {

using Point = std::array<double, 3>;

Point point(const nurbs_io::StreamSample& s) { return {s.x, s.y, s.z}; }
double distance(const Point& a, const Point& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

std::string format(const char* spec, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

std::string sample_label(std::size_t k) { return "sample " + std::to_string(k + 1); }

/// A run of consecutive samples with one fault (off the path, running back): one line for all.
struct Excursion {
  std::size_t first = 0, last = 0, worst = 0, move = 0;
  double worst_mm = 0;
};

/// Pass start points in cells of kPassGridCellMm, for a stream that skips to a later pass.
constexpr double kPassGridCellMm = 1;

class PassStarts {
 public:
  explicit PassStarts(const StreamPath& path) {
    for (std::size_t p = 0; p < path.passes().size(); ++p)
      cells_[key(path.moves()[path.passes()[p].first].start)].push_back(p);
  }
  /// Passes after `after` whose start lies within one cell of q, in order.
  std::vector<std::size_t> near(const Point& q, std::size_t after) const {
    std::vector<std::size_t> out;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(q, dx, dy, dz));
          if (it == cells_.end()) continue;
          for (std::size_t p : it->second)
            if (p > after) out.push_back(p);
        }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  static std::int64_t cell(double v) {
    return static_cast<std::int64_t>(std::floor(std::clamp(v / kPassGridCellMm, -1e15, 1e15)));
  }
  static std::uint64_t key(const Point& p, int dx = 0, int dy = 0, int dz = 0) {
    const auto h = [](std::int64_t v) { return static_cast<std::uint64_t>(v) * 0x9E3779B97F4A7C15ull; };
    return h(cell(p[0]) + dx) ^ (h(cell(p[1]) + dy) >> 1) ^ (h(cell(p[2]) + dz) << 1);
  }
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

class Matcher {
 public:
  Matcher(const StreamPath& path, const nurbs_io::PositionStream& stream, const MatchSettings& settings)
      : path_(path), stream_(stream), settings_(settings), starts_(path), hint_(path.moves().size(), kNone) {
    out_.samples.resize(stream.samples.size());
    out_.passes.resize(path.passes().size());
  }

  StreamMatch run() {
    const auto& s = stream_.samples;
    // The first pass's rapid comes from where the stream starts, if it starts away from it (a
    // G-code program's: a curve file has none): a blend with it reaches into the pass as between passes.
    if (!path_.passes().empty() && !s.empty() && path_.program().segments[0].first_line &&
        distance(point(s[0]), path_.moves()[path_.passes()[0].first].start) > kOffPathMm)
      first_reach_ = path_.rapid_blend_reach(path_.passes()[0].first, point(s[0]), false);
    for (std::size_t k = 0; k < s.size(); ++k) {
      const Point q = point(s[k]);
      step_ = k ? distance(q, point(s[k - 1])) : 0;
      if (on_pass_) on_path_sample(k, q);
      if (!on_pass_) between_sample(k, q);
    }
    close_excursions();
    if (on_pass_) close_pass(true);
    for (std::size_t p = next_pass_; p < path_.passes().size(); ++p) unrun(p, s.size());
    for (const auto& m : out_.samples) {
      if (m.state == SampleState::kOnPath) ++out_.on_path;
      if (m.state == SampleState::kBetweenPasses) ++out_.between_passes;
      if (m.state == SampleState::kOffPath) ++out_.off_path;
    }
    return std::move(out_);
  }

 private:
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

  const PathPass& pass() const { return path_.passes()[pass_]; }
  double feed(std::size_t move) const { return settings_.feed_mm_s[move]; }
  double coverage(std::size_t move) const {
    return settings_.coverage_gap_mm.value_or(kCoverageGapPeriods * feed(move) * settings_.period_s);
  }
  double start_reach(std::size_t p) const { return p == 0 ? first_reach_ : path_.passes()[p].start_reach_mm; }
  double start_allowed(std::size_t p) const { return coverage(path_.passes()[p].first) + start_reach(p); }
  double end_allowed(std::size_t p) const {
    const PathPass& pp = path_.passes()[p];
    return coverage(pp.last) + pp.end_reach_mm;
  }

  PathFoot foot(std::size_t move, const Point& q) {
    PathFoot f = path_.foot(move, q, hint_[move]);
    hint_[move] = f.u;
    ++out_.feet;
    return f;
  }

  /// The nearest point of moves [first, ...] to q: `first` always, then each following move of
  /// the pass while its box lies within `reach` of `from` (at most kMaxWindowMoves), nearest box
  /// first, each only while its box is nearer q than the best so far (a stream far off the path
  /// would otherwise find every move of its window nearer than the last: StreamMatch.
  /// AStreamFarOffItsPassFindsEachFootAmongFewMoves). The distance is the union's. Of points as
  /// near within kFootTieMm (a path that folds back over itself), the first not behind
  /// `progress`: the stream goes on along the path, not back.
  PathFoot nearest(std::size_t first, std::size_t last, const Point& q, const Point& from, double reach,
                   double progress) {
    ties_.assign(1, foot(first, q));
    double lo = ties_[0].distance.lo, best = ties_[0].distance.hi;
    boxes_.clear();
    for (std::size_t j = first + 1; j <= last && j - first <= kMaxWindowMoves; ++j) {
      if (path_.box_distance(j, from) > reach) break;
      if (const double d = path_.box_distance(j, q); d <= best + kFootTieMm) boxes_.push_back({d, j});
    }
    std::sort(boxes_.begin(), boxes_.end());
    for (const auto& [box, j] : boxes_) {
      if (box > best + kFootTieMm) break;
      const PathFoot f = foot(j, q);
      lo = std::min(lo, f.distance.lo);
      best = std::min(best, f.distance.hi);
      ties_.push_back(f);
    }
    std::sort(ties_.begin() + 1, ties_.end(), [](const PathFoot& a, const PathFoot& b) { return a.move < b.move; });
    const PathFoot* pick = nullptr;
    for (const PathFoot& f : ties_) {
      if (!(f.distance.hi <= best + kFootTieMm)) continue;
      const bool ahead = path_.progress_mm(f) >= progress - kProgressBackToleranceMm;
      if (!pick) {
        pick = &f;
        continue;
      }
      const bool pick_ahead = path_.progress_mm(*pick) >= progress - kProgressBackToleranceMm;
      if (ahead && !pick_ahead) pick = &f;
    }
    PathFoot out = *pick;
    out.distance.lo = std::min(lo, out.distance.hi);
    return out;
  }

  void record(std::size_t k, const PathFoot& f, SampleState state) {
    SampleMatch& m = out_.samples[k];
    m.move = static_cast<std::uint32_t>(f.move);
    m.state = state;
    m.by_fallback = f.by_fallback;
    m.by_wide = f.by_wide;
    m.fraction = f.fraction;
    m.u = f.u;
    m.distance = f.distance;
  }

  void on_path_sample(std::size_t k, const Point& q) {
    // The last foot lies within d_prev of the last sample on the path, this sample within
    // `away` of that one: its nearest point within 2 (away + d_prev) of the last foot, on moves
    // that pass within that of the last sample plus d_prev.
    const Point anchor = point(stream_.samples[last_on_]);
    const double away = distance(q, anchor);
    const double reach = 2 * (away + d_prev_) + kMatchWindowSlackMm + d_prev_;
    PathFoot best = nearest(move_, pass().last, q, anchor, reach, progress_);
    // Near the pass's end, the next pass may already hold the stream (its start a hair away).
    if (remaining() <= end_allowed(pass_) && pass_ + 1 < path_.passes().size()) {
      if (const auto next = acquire(pass_ + 1, q); next && next->distance.hi < best.distance.hi) {
        close_pass(false);
        enter(pass_ + 1, k, *next);
        return;
      }
    }
    // Over its move's promise near the pass's end: the blend into the rapid after it, a move
    // the path does not hold (as near its start, acquire()).
    // Off its promise near the end, or beside the end itself (its foot clamped there): the
    // stream has left into what follows, a rapid the path does not hold.
    const bool beyond_end =
        path_.progress_mm(best) >= pass().s_end_mm - kPassEndFootMm && best.distance.lo > kCornerDeviationSlackMm;
    // Or moving away from the path near its end, the foot all but still: a retract.
    const bool away_from_end = best.distance.hi > d_prev_ + kPassEndFootMm &&
                               path_.progress_mm(best) - progress_ < kLeavingFootAdvance * step_;
    const bool leaving = remaining() <= end_allowed(pass_) && (over_promise(best) || beyond_end || away_from_end);
    const bool off = !(best.distance.hi <= path_.on_path_mm(best));
    // Still entering the pass (its start's allowance): a stream that leaves was passing by (a
    // rapid along the pass's first move), one that runs back is still coming to the start.
    if (entering_ && (off || leaving)) {
      // Leaving a pass it is still entering: passing by, unless the samples on it carry the
      // pass's own line tags (a pass shorter than its start's allowance, between two rapids,
      // run whole: StreamMatch.AShortPassBetweenRapidsThatTheStreamTagsIsRun).
      if (!(leaving && tagged_on_pass(last_on_))) return cancel_entry(k, q);
      entering_ = false;
    }
    if (entering_ && path_.progress_mm(best) < progress_ - kProgressBackToleranceMm) {
      unmark(entry_sample_, k);
      return enter(pass_, k, best);
    }
    if (entering_ && path_.progress_mm(best) - pass().s_begin_mm > start_allowed(pass_)) entering_ = false;
    if (leaving || off) {
      if (remaining() <= end_allowed(pass_)) {  // it left the pass at its end
        close_pass(false);
        return;
      }
      note(off_, k, move_, best.distance.hi);
      record(k, best, SampleState::kOffPath);
      out_.samples[k].move = static_cast<std::uint32_t>(move_);
      return;
    }
    close(off_, "leaves the path in the middle of a pass", "off it");
    // A sample d off the path may have its foot behind the last by up to about 2 d where the
    // path bends tighter than d (an offset curve's evolute): that much is no running back.
    const double s = path_.progress_mm(best);
    if (s < progress_ - kProgressBackToleranceMm - 2 * (best.distance.hi + d_prev_)) {
      note(back_, k, best.move, progress_ - s);
    } else {
      close(back_, "runs back along the path", "behind the stream's progress");
    }
    // A jump: a step over 3 F T away from the pass's ends, where rapids blend in and out.
    if (step_ > kStreamJumpFeedFactor * feed(best.move) * settings_.period_s && k > 0 && !entering_ &&
        remaining() > end_allowed(pass_))
      out_.faults.push_back(sample_label(k) + ": the stream jumps " + format("%.6g mm", step_) + " in one period (" +
                            format("%.3g", step_ / (feed(best.move) * settings_.period_s)) + " F T at F " +
                            format("%g mm/s", feed(best.move)) + "), to " + move_label(path_, best.move));
    record(k, best, SampleState::kOnPath);
    if (s >= progress_) progress_ = s, move_ = best.move;
    d_prev_ = best.distance.hi;
    last_on_ = k;
  }

  void between_sample(std::size_t k, const Point& q) {
    if (next_pass_ < path_.passes().size()) {
      if (const auto f = acquire(next_pass_, q)) return enter(next_pass_, k, *f);
      // A later pass whose start is here (the ones between were skipped): by the line tag, if any.
      for (std::size_t p : starts_.near(q, next_pass_)) {
        const auto& tag = stream_.samples[k].line;
        const nurbs_io::LoadedCurve& first = path_.program().segments[path_.passes()[p].first];
        if (tag && first.first_line &&
            (*tag < static_cast<long>(first.first_line) ||
             *tag > static_cast<long>(path_.program().segments[path_.passes()[p].last].last_line)))
          continue;
        if (const auto f = acquire(p, q)) {
          for (std::size_t skipped = next_pass_; skipped < p; ++skipped) unrun(skipped, k);
          return enter(p, k, *f);
        }
      }
    }
    SampleMatch& m = out_.samples[k];
    m.state = SampleState::kBetweenPasses;
    m.distance = {0, 0};
  }

  /// The sample's foot near pass p's start, if it lies on the path there.
  std::optional<PathFoot> acquire(std::size_t p, const Point& q) {
    const PathPass& pp = path_.passes()[p];
    const double allowed = start_allowed(p);
    const Point& start = path_.moves()[pp.first].start;
    if (distance(q, start) > allowed + kOffPathMm) return std::nullopt;
    PathFoot best = nearest(pp.first, pp.last, q, start, allowed + kMatchWindowSlackMm, pp.s_begin_mm);
    if (!(best.distance.hi <= kOffPathMm) || over_promise(best)) return std::nullopt;
    // Within the blend's reach of the start: still the rapid's blend, unless on the path itself.
    // Beside an open pass's start itself (its foot clamped there): still coming. (A closed
    // pass's start is its end too: a sample there may lie beside the path.)
    const double in = path_.progress_mm(best) - pp.s_begin_mm;
    const bool off_start = best.distance.lo > kCornerDeviationSlackMm;
    const bool closed = distance(start, path_.moves()[pp.last].end) <= kJoinedEndsMm;
    if (in > allowed || (off_start && (in < start_reach(p) || (in <= kPassEndFootMm && !closed)))) return std::nullopt;
    return best;
  }

  /// Whether sample k's line tag names a line of the current pass.
  bool tagged_on_pass(std::size_t k) const {
    const auto& tag = stream_.samples[k].line;
    const auto& segs = path_.program().segments;
    const std::size_t first = segs[pass().first].first_line, last = segs[pass().last].last_line;
    return tag && first && *tag >= static_cast<long>(first) && *tag <= static_cast<long>(last);
  }

  /// Whether the foot lies farther from the path than its move's path control promises: near a
  /// pass's ends, the stream still (already) in its blend with a rapid.
  bool over_promise(const PathFoot& f) const {
    const std::optional<double>& tol = path_.moves()[f.move].tolerance_mm;
    return tol && f.distance.lo > *tol + kCornerDeviationSlackMm;
  }

  /// Samples [from, to) back to between passes: an entry taken back.
  void unmark(std::size_t from, std::size_t to) {
    for (std::size_t j = from; j < to; ++j) out_.samples[j] = SampleMatch{};
  }

  /// The entry into the current pass taken back: the stream passed by its start.
  void cancel_entry(std::size_t k, const Point& q) {
    unmark(entry_sample_, k);
    out_.passes[pass_] = PassCoverage{};
    on_pass_ = entering_ = false;
    next_pass_ = pass_;
    between_sample(k, q);
  }

  void enter(std::size_t p, std::size_t k, const PathFoot& f) {
    on_pass_ = entering_ = true;
    entry_sample_ = k;
    pass_ = p;
    next_pass_ = p + 1;
    move_ = f.move;
    progress_ = path_.progress_mm(f);
    d_prev_ = f.distance.hi;
    record(k, f, SampleState::kOnPath);
    last_on_ = k;
    PassCoverage& c = out_.passes[p];
    c.first_sample = k;
    c.start_gap_mm = progress_ - path_.passes()[p].s_begin_mm;
  }

  double remaining() const { return pass().s_end_mm - progress_; }

  void close_pass(bool stream_ended) {
    close_excursions();
    entering_ = false;
    PassCoverage& c = out_.passes[pass_];
    if (c.start_gap_mm > start_allowed(pass_))
      out_.faults.push_back(pass_label(pass_) + ": the stream starts " + format("%.6g mm", c.start_gap_mm) +
                            " after its start, at " + sample_label(*c.first_sample) + limit(start_allowed(pass_)));
    c.last_sample = last_on_;
    c.end_gap_mm = std::max(0.0, remaining());
    if (c.end_gap_mm > end_allowed(pass_))
      out_.faults.push_back(pass_label(pass_) + ": the stream stops " + format("%.6g mm", c.end_gap_mm) +
                            " before its end, at " + sample_label(last_on_) + " (" + move_label(path_, move_) + ")" +
                            limit(end_allowed(pass_)) + (stream_ended ? "; the stream ends there" : ""));
    on_pass_ = false;
  }

  void unrun(std::size_t p, std::size_t k) {
    out_.faults.push_back(pass_label(p) + ": no sample ran it" +
                          (k < stream_.samples.size() ? " (the stream goes on at " + sample_label(k) + ")"
                                                      : std::string(" (the stream ended first)")));
  }

  std::string limit(double allowed) const {
    return settings_.coverage_gap_mm
               ? " (limit " + format("%g mm", allowed) + ", --coverage-tol and the blend's reach)"
               : " (limit " + format("%g mm", allowed) + ": " + format("%g", kCoverageGapPeriods) +
                     " periods at the feed and the blend's reach)";
  }

  std::string pass_label(std::size_t p) const {
    const PathPass& pp = path_.passes()[p];
    std::string s =
        "pass " + std::to_string(p + 1) + " (moves " + std::to_string(pp.first + 1) + "-" + std::to_string(pp.last + 1);
    const auto& segs = path_.program().segments;
    if (segs[pp.first].first_line)
      s += ", lines " + std::to_string(segs[pp.first].first_line) + "-" + std::to_string(segs[pp.last].last_line);
    return s + ")";
  }

  void note(std::optional<Excursion>& e, std::size_t k, std::size_t move, double amount) {
    if (!e) e = Excursion{k, k, k, move, amount};
    e->last = k;
    if (amount > e->worst_mm) e->worst_mm = amount, e->worst = k, e->move = move;
  }

  void close(std::optional<Excursion>& e, const char* what, const char* relative) {
    if (!e) return;
    const std::string samples = e->first == e->last
                                    ? sample_label(e->first)
                                    : "samples " + std::to_string(e->first + 1) + "-" + std::to_string(e->last + 1);
    out_.faults.push_back(samples + ": the stream " + what + " (" + move_label(path_, e->move) + "): up to " +
                          format("%.6g mm", e->worst_mm) + " " + relative + ", at " + sample_label(e->worst));
    e.reset();
  }

  void close_excursions() {
    close(off_, "leaves the path in the middle of a pass", "off it");
    close(back_, "runs back along the path", "behind the stream's progress");
  }

  const StreamPath& path_;
  const nurbs_io::PositionStream& stream_;
  const MatchSettings& settings_;
  PassStarts starts_;
  std::vector<double> hint_;                           ///< per move: the last foot's parameter on it
  std::vector<PathFoot> ties_;                         ///< nearest()'s candidates
  std::vector<std::pair<double, std::size_t>> boxes_;  ///< nearest()'s window: box distance, move
  StreamMatch out_;
  bool on_pass_ = false, entering_ = false;
  std::size_t entry_sample_ = 0;
  std::size_t pass_ = 0, next_pass_ = 0, move_ = 0, last_on_ = 0;
  double progress_ = 0, d_prev_ = 0, step_ = 0, first_reach_ = 0;
  std::optional<Excursion> off_, back_;
};

}  // namespace

std::string move_label(const StreamPath& path, std::size_t move) {
  const auto& seg = path.program().segments[move];
  std::string s = "move " + std::to_string(move + 1);
  if (seg.first_line) s += " (line " + std::to_string(seg.first_line) + ")";
  return s;
}

StreamMatch match_stream(const StreamPath& path, const nurbs_io::PositionStream& stream,
                         const MatchSettings& settings) {
  return Matcher(path, stream, settings).run();
}

}  // namespace nurbs_verify
