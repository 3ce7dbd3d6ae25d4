#include "nurbs_verify/jerk_time_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace nurbs_verify {
namespace {

/// Most interior checkpoints (the lowest binding minima are kept): leaving one out only
/// drops a constraint, so the bound stays a bound; the cap keeps its cost bounded on a curve
/// whose limit is flat and noisy where the jerk-free profile follows it.
constexpr std::size_t kMaxInteriorCheckpoints = 64;

/// The feed envelope on one side of a checkpoint: v(r) <= min(m + F^(alpha, r), V) at time r
/// from it (r >= 0), F^ = max(0, F) the running maximum of F(alpha, r) = int_0^r min(A,
/// alpha + J x) dx (F dips below 0 first when alpha < 0; any larger function is still an
/// envelope, and a non-decreasing one makes the distance monotone in the time).
struct Envelope {
  double m, alpha, A, J, V;

  double r0() const { return (A - alpha) / J; }  // where the acceleration saturates at A
  double f(double r) const {                     // F(alpha, r)
    const double t = r0();
    if (r <= t) return alpha * r + 0.5 * J * r * r;
    return alpha * t + 0.5 * J * t * t + A * (r - t);
  }
  double integral_f(double y) const {  // int_0^y F
    const double t = r0();
    if (y <= t) return y * y * (0.5 * alpha + J * y / 6.0);
    const double ft = alpha * t + 0.5 * J * t * t;
    return t * t * (0.5 * alpha + J * t / 6.0) + ft * (y - t) + 0.5 * A * (y - t) * (y - t);
  }
  double zero_end() const { return alpha < 0 ? -2.0 * alpha / J : 0.0; }  // F < 0 on (0, zero_end)
  double f_hat(double r) const { return r <= zero_end() ? 0.0 : f(r); }
  double integral_f_hat(double y) const {
    const double z = zero_end();
    if (y <= z) return 0.0;
    return integral_f(y) - integral_f(z);
  }
  double value(double r) const { return std::min(m + f_hat(r), V); }
  /// First r where m + F^ reaches V.
  double reach_v() const {
    const double target = V - m;
    if (target <= 0) return 0.0;
    const double t = r0(), ft = alpha * t + 0.5 * J * t * t;
    if (target <= ft) return (-alpha + std::sqrt(alpha * alpha + 2.0 * J * target)) / J;
    return t + (target - ft) / A;
  }
  /// int_0^x min(m + F^, V): the most distance the envelope allows in time x.
  double distance(double x) const {
    const double rv = reach_v();
    if (x <= rv) return m * x + integral_f_hat(x);
    return m * rv + integral_f_hat(rv) + V * (x - rv);
  }
};

/// The most distance a motion can cover in time T leaving one checkpoint under envelope
/// `out` and arriving at the next under `in`: int_0^T min(out(r), in(T - r)) dr. Any split
/// point c bounds it by out.distance(c) + in.distance(T - c); the crossing of the two (found
/// by bisection: out rises, in(T - r) falls) makes that the integral itself. `rate` gets
/// d/dT of it, the envelope's value at the crossing.
double reachable_distance(const Envelope& out, const Envelope& in, double T, double& rate) {
  double lo = 0, hi = T;
  for (int k = 0; k < 60 && hi - lo > 1e-10 * T; ++k) {
    const double c = 0.5 * (lo + hi);
    (out.value(c) < in.value(T - c) ? lo : hi) = c;
  }
  const double c = 0.5 * (lo + hi);
  rate = in.value(T - c);
  return out.distance(c) + in.distance(T - c);
}

/// The least time of a segment of length D between the two envelopes: the root of
/// reachable_distance(T) = D (non-decreasing in T), by Newton from the bracket's upper end
/// (the distance is convex wherever the envelopes still rise, so the steps stay above the
/// root there), safeguarded by bisection; returns the bracket's lower end, where the
/// distance still falls short of D.
double segment_time(const Envelope& out, const Envelope& in, double D) {
  double rate = 0;
  double lo = D / out.V;  // nothing covers D faster than at V_max
  double hi = 2 * lo;
  for (int k = 0; reachable_distance(out, in, hi, rate) < D; ++k) {
    if (k > 200) throw std::runtime_error("jerk_limited_time_bound: no time covers the segment");
    lo = hi, hi *= 2;
  }
  double T = hi;
  for (int k = 0; k < 100; ++k) {
    const double d = reachable_distance(out, in, T, rate);
    (d < D ? lo : hi) = T;
    if (hi - lo <= 1e-13 * hi) break;
    double next = rate > 0 ? T - (d - D) / rate : lo;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - T) <= 1e-13 * hi) {  // converged from above: close the bracket from below
      next = hi * (1 - 1e-12);
      if (!(next > lo)) break;
    }
    T = next;
  }
  return lo;
}

struct Checkpoint {
  double s, m;
  bool at_rest;        ///< feed 0 there: the acceleration is 0 too
  std::size_t sample;  ///< its index among the samples
};

/// Refuses inputs the bound is not defined for (std::invalid_argument naming the sample).
void check_input(const JerkBoundInput& in) {
  const std::size_t n = in.s.size();
  if (n < 2 || in.limit.size() != n) throw std::invalid_argument("jerk_limited_time_bound: needs two samples or more");
  if (!(in.max_feed > 0) || !(in.accel > 0) || !(in.jerk > 0) || !std::isfinite(in.max_feed) ||
      !std::isfinite(in.accel) || !std::isfinite(in.jerk))
    throw std::invalid_argument("jerk_limited_time_bound: V_max, A_max and J_max must be finite and > 0");
  if (in.accel_cells < 1) throw std::invalid_argument("jerk_limited_time_bound: needs one acceleration cell or more");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(in.limit[i] >= 0) || !std::isfinite(in.limit[i]))
      throw std::invalid_argument("jerk_limited_time_bound: sample " + std::to_string(i) + ": bad limit");
    if (i > 0 && !(in.s[i] > in.s[i - 1]))
      throw std::invalid_argument("jerk_limited_time_bound: sample " + std::to_string(i) + ": s does not increase");
  }
}

/// The jerk-free profile (backward and forward scans, d(v^2)/ds in [-2A, 2A]); it tells
/// which minima bind: where it runs below the limit, the limit there constrains nothing.
std::vector<double> jerk_free_profile(const JerkBoundInput& in) {
  const std::size_t n = in.s.size();
  const double A = in.accel, V = in.max_feed;
  std::vector<double> free(n);
  for (std::size_t i = 0; i < n; ++i) free[i] = std::min(in.limit[i], V);
  free[0] = std::min(free[0], in.start_feed);
  free[n - 1] = std::min(free[n - 1], in.end_feed);
  for (std::size_t i = n - 1; i-- > 0;)
    free[i] = std::min(free[i], std::sqrt(free[i + 1] * free[i + 1] + 2 * A * (in.s[i + 1] - in.s[i])));
  for (std::size_t i = 1; i < n; ++i)
    free[i] = std::min(free[i], std::sqrt(free[i - 1] * free[i - 1] + 2 * A * (in.s[i] - in.s[i - 1])));
  return free;
}

/// The start, the binding minima of the limit (at most kMaxInteriorCheckpoints, the lowest)
/// and the end.
std::vector<Checkpoint> checkpoints(const JerkBoundInput& in, const std::vector<double>& free) {
  const std::size_t n = in.s.size();
  std::vector<Checkpoint> interior;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double l = in.limit[i];
    const bool minimum = l < in.limit[i - 1] && l <= in.limit[i + 1] && l < in.max_feed;
    if (minimum && free[i] >= l * (1 - 1e-9)) interior.push_back({in.s[i] - in.s[0], l, l == 0, i});
  }
  if (interior.size() > kMaxInteriorCheckpoints) {
    std::nth_element(interior.begin(), interior.begin() + kMaxInteriorCheckpoints, interior.end(),
                     [](const Checkpoint& a, const Checkpoint& b) { return a.m < b.m; });
    interior.resize(kMaxInteriorCheckpoints);
    std::sort(interior.begin(), interior.end(), [](const Checkpoint& a, const Checkpoint& b) { return a.s < b.s; });
  }
  std::vector<Checkpoint> cp{{0.0, free[0], free[0] == 0, 0}};
  cp.insert(cp.end(), interior.begin(), interior.end());
  cp.push_back({in.s[n - 1] - in.s[0], free[n - 1], free[n - 1] == 0, n - 1});
  return cp;
}

/// The jerk-free profile is the fastest feed any acceleration-limited motion can have at
/// each s, so a stretch takes at least its time there: between two samples, the "tent" of
/// +A then -A from feed to feed (the same argument as nurbs::time_optimal_bound, done here
/// on this file's own scans). Time from sample 0 to sample i.
std::vector<double> jerk_free_times(const JerkBoundInput& in, const std::vector<double>& free) {
  const std::size_t n = in.s.size();
  const double A = in.accel;
  std::vector<double> free_time(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double a = free[i], b = free[i + 1], ds = in.s[i + 1] - in.s[i];
    const double peak = std::sqrt(std::max({(a * a + b * b) * 0.5 + A * ds, a * a, b * b}));
    free_time[i + 1] = free_time[i] + ((peak - a) + (peak - b)) / A;
  }
  return free_time;
}

/// Acceleration cells [lo, hi] of a checkpoint: accel_cells of [-A, A], one cell {0} at rest.
std::vector<std::pair<double, double>> cells_of(const JerkBoundInput& in, const Checkpoint& c) {
  const double A = in.accel;
  std::vector<std::pair<double, double>> cells;
  if (c.at_rest) return std::vector<std::pair<double, double>>{{0.0, 0.0}};
  const int m = in.accel_cells;
  for (int k = 0; k < m; ++k) cells.emplace_back(-A + 2 * A * k / m, -A + 2 * A * (k + 1) / m);
  return cells;
}

}  // namespace

JerkBound jerk_limited_time_bound(const JerkBoundInput& in) {
  check_input(in);
  const std::size_t n = in.s.size();
  const double A = in.accel, J = in.jerk, V = in.max_feed;
  const std::vector<double> free = jerk_free_profile(in);
  const std::vector<Checkpoint> cp = checkpoints(in, free);
  const std::vector<double> free_time = jerk_free_times(in, free);
  // The dynamic programme over the checkpoints' acceleration cells. Each segment takes the
  // larger of two bounds: the envelopes see only the checkpoints, the jerk-free profile only
  // the acceleration.
  std::vector<std::pair<double, double>> cells = cells_of(in, cp[0]);
  std::vector<double> cost(cells.size(), 0.0);
  for (std::size_t i = 0; i + 1 < cp.size(); ++i) {
    const auto next_cells = cells_of(in, cp[i + 1]);
    std::vector<double> next_cost(next_cells.size(), std::numeric_limits<double>::infinity());
    const double D = cp[i + 1].s - cp[i].s;
    const double jerk_free = free_time[cp[i + 1].sample] - free_time[cp[i].sample];
    for (std::size_t b = 0; b < next_cells.size(); ++b) {
      // Arriving with acceleration alpha: before it the feed is at most m + F(-alpha, r),
      // largest for the cell's lowest alpha.
      const Envelope arrive{cp[i + 1].m, -next_cells[b].first, A, J, V};
      for (std::size_t a = 0; a < cells.size(); ++a) {
        if (!(cost[a] < next_cost[b])) continue;                  // cannot improve (times are >= 0)
        const Envelope leave{cp[i].m, cells[a].second, A, J, V};  // largest for the highest alpha
        next_cost[b] = std::min(next_cost[b], cost[a] + std::max(jerk_free, segment_time(leave, arrive, D)));
      }
    }
    cells = next_cells;
    cost = std::move(next_cost);
  }
  JerkBound out;
  // The bisections stop within 1e-13 of the time; the margin covers their rounding. The
  // jerk-free time of the whole curve is a bound on its own (and the same figure as
  // nurbs::time_optimal_bound on these samples): never report less.
  out.time_s = std::max(*std::min_element(cost.begin(), cost.end()) * (1 - 1e-9), free_time[n - 1]);
  out.checkpoints = cp.size();
  return out;
}

}  // namespace nurbs_verify
