/* A plug-in in plain C: the paper's second-order Taylor update (eq. 10) at the commanded feed,
 * over its own rational de Boor evaluation (Piegl & Tiller A2.2, A2.3 and eq. 4.8), with the
 * safeguards the built-in taylor2 documents for degenerate points (a stationary span, |C'| = 0,
 * eq. 10's series past its range, a step below the resolution of u, an arc over 2 V T). It shares
 * no code with the suite: nurbs-verify and nurbs-stress measure it like the built-in taylor2,
 * which it follows period for period.
 *
 * Built against the installed package: find_package(nurbs_interp) gives nurbs::plugin_abi.
 * Also exports "c-taylor2-scurve", a planner (ABI 2): the same update stepped by a jerk-limited
 * feed law over the curve's arc length (scurve.h) from the start feed to the end one, keeping
 * A_max, J_max and both feeds; "c-taylor2-bare" (eq. 10 alone, no safeguard: what the stress
 * cases break); and "taylor2-drifting", whose planned feed creeps upwards by 1 % a period after
 * period 100, for the suite's tests. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nurbs_interp/plugin.h"
#include "scurve.h"

enum { kMaxOrder = 16 };     /* degree <= 15, the suite's kMaxDegree */
enum { kMaxDerivative = 3 }; /* the third only where the first two vanish */
enum { kMaxStepHalvings = 128 };
static const double kTailMerge = 1e-9;         /* leftover merged into the last step, of its du */
static const double kMaxPeriodArcFactor = 2.0; /* longest arc bound of a period, in V T */
static const uint32_t kFlagSafeguard = 1u;     /* a safeguard shaped the period */

enum { kArcPiecesPerSpan = 16 };           /* the planner's arc length: Gauss-Legendre on each piece */
enum { kArcNewtonIterations = 8 };         /* the planner's step onto its law's arc */
static const double kArcNewtonTol = 1e-13; /* of the period's arc */
enum { kArcRefineDepth = 10 };             /* halvings of a period's arc, at most */
static const double kArcRefineTol = 1e-14; /* of the arc: halves agreeing with the whole */

enum variant { kSafeguarded, kBare, kDrifting, kScurve };

struct nurbs_plugin_instance {
  nurbs_plugin_curve curve;
  nurbs_plugin_settings settings;
  enum variant variant;
  unsigned char* stationary; /* stationary[s]: span s has its p+1 control points equal */
  long k;                    /* periods done */
  double u, u_begin, u_end, end_snap;
  size_t span;
  double d[kMaxDerivative + 1][3]; /* C, C', C'' (the third on demand) at u */
  int finished;
  scurve law; /* the planner's feed law (kScurve) */
};

/* The knot span of u: knots[s] <= u < knots[s + 1], the last non-empty one at u_end (A2.1). */
static size_t find_span(const nurbs_plugin_curve* c, double u) {
  const size_t n = c->point_count - 1, p = (size_t)c->degree;
  if (u >= c->knots[n + 1]) return n;
  size_t lo = p, hi = n + 1;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (u < c->knots[mid])
      hi = mid;
    else
      lo = mid;
  }
  return lo;
}

/* Basis functions and their derivatives up to order nd at u in span s (A2.3); orders above
 * the degree are zero. */
static void basis_derivatives(const nurbs_plugin_curve* c, size_t s, double u, int nd,
                              double ders[kMaxDerivative + 1][kMaxOrder]) {
  const int p = c->degree, top = nd < p ? nd : p;
  double ndu[kMaxOrder][kMaxOrder], left[kMaxOrder], right[kMaxOrder], a[2][kMaxOrder];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - c->knots[s + 1 - (size_t)j];
    right[j] = c->knots[s + (size_t)j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double t = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * t;
      saved = left[j - r] * t;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
  for (int k = top + 1; k <= nd; ++k)
    for (int j = 0; j <= p; ++j) ders[k][j] = 0.0;
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= top; ++k) {
      double dk = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        dk = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk, j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        dk += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        dk += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = dk;
      const int t = s1;
      s1 = s2, s2 = t;
    }
  }
  for (int k = 1, f = p; k <= top; ++k, f *= p - k + 1)
    for (int j = 0; j <= p; ++j) ders[k][j] *= f;
}

/* C and its derivatives up to order nd (2 or 3) of the rational curve at u in span s:
 * homogeneous derivatives, then eq. 4.8, C^(k) = (A^(k) - sum_i binom(k, i) w^(i) C^(k-i)) / w. */
static void evaluate(nurbs_plugin_instance* self, double u, size_t s, int nd) {
  static const double binom[kMaxDerivative + 1][kMaxDerivative + 1] = {{1}, {1, 1}, {1, 2, 1}, {1, 3, 3, 1}};
  const nurbs_plugin_curve* c = &self->curve;
  const size_t p = (size_t)c->degree;
  double ders[kMaxDerivative + 1][kMaxOrder], A[kMaxDerivative + 1][3] = {{0}}, w[kMaxDerivative + 1] = {0};
  basis_derivatives(c, s, u, nd, ders);
  for (size_t j = 0; j <= p; ++j) {
    const size_t i = s - p + j;
    const double wi = c->weights[i];
    for (int k = 0; k <= nd; ++k) {
      w[k] += ders[k][j] * wi;
      for (int x = 0; x < 3; ++x) A[k][x] += ders[k][j] * wi * c->points[3 * i + (size_t)x];
    }
  }
  for (int k = 0; k <= nd; ++k)
    for (int x = 0; x < 3; ++x) {
      double v = A[k][x];
      for (int i = 1; i <= k; ++i) v -= binom[k][i] * w[i] * self->d[k - i][x];
      self->d[k][x] = v / w[0];
    }
}

static void move_to(nurbs_plugin_instance* self, double u) {
  self->span = find_span(&self->curve, u);
  evaluate(self, u, self->span, 2);
}

static double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void reset(nurbs_plugin_instance* self) {
  self->k = 0;
  self->finished = 0;
  self->u = self->u_begin;
  move_to(self, self->u);
}

static int is_stationary_span(const nurbs_plugin_curve* c, size_t s) {
  const double* first = c->points + 3 * (s - (size_t)c->degree);
  for (size_t i = s - (size_t)c->degree + 1; i <= s; ++i)
    for (size_t x = 0; x < 3; ++x)
      if (c->points[3 * i + x] != first[x]) return 0;
  return 1;
}

static nurbs_plugin_instance* create(const nurbs_plugin_curve* curve, const nurbs_plugin_settings* settings,
                                     char* error, size_t error_size, enum variant variant) {
  if (curve->degree < 1 || curve->degree >= kMaxOrder) {
    snprintf(error, error_size, "degree %d: this plug-in takes 1 to %d", curve->degree, kMaxOrder - 1);
    return NULL;
  }
  nurbs_plugin_instance* self = calloc(1, sizeof *self);
  unsigned char* stationary = calloc(curve->point_count, 1);
  if (!self || !stationary) {
    free(self);
    free(stationary);
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  self->curve = *curve;
  self->settings = *settings;
  self->variant = variant;
  self->stationary = stationary;
  for (size_t s = (size_t)curve->degree; s < curve->point_count; ++s) stationary[s] = is_stationary_span(curve, s);
  self->u_begin = curve->knots[curve->degree];
  self->u_end = curve->knots[curve->point_count];
  /* Steps landing within this of u_end finish the curve (8 ulps of its scale), or within
   * kTailMerge of the step: the built-in's rule, so both end on the same period. */
  const double scale = fmax(fabs(self->u_end), self->u_end - self->u_begin);
  self->end_snap = 8.0 * DBL_EPSILON * scale;
  reset(self);
  return self;
}

/* The arc over [a, b] inside knot span s: 5-point Gauss-Legendre of |C'| (leaves self->d). */
static double span_arc(nurbs_plugin_instance* self, size_t s, double a, double b) {
  static const double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                   0.2369268850561891};
  double arc = 0;
  for (int i = 0; i < 5; ++i) {
    evaluate(self, 0.5 * (a + b) + 0.5 * (b - a) * node[i], s, 1);
    arc += 0.5 * (b - a) * weight[i] * sqrt(dot3(self->d[1], self->d[1]));
  }
  return arc;
}

/* span_arc refined: halves until the two agree with the whole to kArcRefineTol (adaptive
 * Gauss-Legendre), at most kArcRefineDepth levels (leaves self->d). */
static double refined_arc(nurbs_plugin_instance* self, size_t s, double a, double b, double whole, int depth) {
  const double m = 0.5 * (a + b);
  const double left = span_arc(self, s, a, m), right = span_arc(self, s, m, b);
  if (depth >= kArcRefineDepth || fabs(left + right - whole) <= kArcRefineTol * (left + right)) return left + right;
  return refined_arc(self, s, a, m, left, depth + 1) + refined_arc(self, s, m, b, right, depth + 1);
}

/* The arc from a to b (a <= b), each knot span's part by refined_arc (leaves self->d). */
static double arc_between(nurbs_plugin_instance* self, double a, double b) {
  double arc = 0;
  const size_t last = self->curve.point_count - 1;
  b = fmin(b, self->u_end);
  for (size_t s = find_span(&self->curve, a); a < b && s <= last; ++s) {
    const double end = fmin(b, self->curve.knots[s + 1]);
    if (end > a && !self->stationary[s]) arc += refined_arc(self, s, a, end, span_arc(self, s, a, end), 0);
    a = end;
  }
  return arc;
}

/* The curve's arc length: refined_arc on kArcPiecesPerSpan pieces of each knot span. */
static double arc_length(nurbs_plugin_instance* self) {
  const nurbs_plugin_curve* c = &self->curve;
  double length = 0;
  for (size_t s = (size_t)c->degree; s < c->point_count; ++s) {
    const double a = c->knots[s], b = c->knots[s + 1];
    if (!(b > a) || self->stationary[s]) continue;
    const double h = (b - a) / kArcPiecesPerSpan;
    for (int piece = 0; piece < kArcPiecesPerSpan; ++piece) {
      const double x = a + piece * h, y = a + (piece + 1) * h;
      length += refined_arc(self, s, x, y, span_arc(self, s, x, y), 0);
    }
  }
  return length;
}

/* A planner follows its law's s(t), not eq. 10's estimate of it: Newton on the arc from u to
 * u_next, arc(u, u_next) = ds, from eq. 10's u_next (leaves self->d at u). */
static double follow_arc(nurbs_plugin_instance* self, double u_next, double ds) {
  const double u = self->u;
  for (int i = 0; i < kArcNewtonIterations && u_next > u; ++i) {
    const double miss = arc_between(self, u, u_next) - ds;
    move_to(self, u_next);
    const double speed = sqrt(dot3(self->d[1], self->d[1]));
    if (fabs(miss) <= kArcNewtonTol * ds || !(speed > 0)) break;
    const double next = u_next - miss / speed;
    u_next = next > u ? fmin(next, self->u_end) : u + 0.5 * (u_next - u); /* not behind u: halve */
  }
  move_to(self, u);
  return u_next;
}

/* The planner: create() plus its feed law, or NULL when the start and end feeds cannot be kept. */
static nurbs_plugin_instance* create_scurve(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s, char* e,
                                            size_t n) {
  nurbs_plugin_instance* self = create(c, s, e, n, kScurve);
  if (!self) return NULL;
  const double length = arc_length(self);
  reset(self);
  if (s->start_feed_mm_s > s->feed_mm_s || s->end_feed_mm_s > s->feed_mm_s ||
      scurve_plan(&self->law, length, s->start_feed_mm_s, s->feed_mm_s, s->end_feed_mm_s, s->max_accel_mm_s2,
                  s->max_jerk_mm_s3) != 0) {
    snprintf(e, n, "start feed %g and end feed %g mm/s cannot both be kept over the curve's %g mm at feed %g mm/s",
             s->start_feed_mm_s, s->end_feed_mm_s, length, s->feed_mm_s);
    free(self->stationary);
    free(self);
    return NULL;
  }
  return self;
}

static nurbs_plugin_instance* create_safeguarded(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s, char* e,
                                                 size_t n) {
  return create(c, s, e, n, kSafeguarded);
}
static nurbs_plugin_instance* create_bare(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s, char* e,
                                          size_t n) {
  return create(c, s, e, n, kBare);
}
static nurbs_plugin_instance* create_drifting(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s, char* e,
                                              size_t n) {
  return create(c, s, e, n, kDrifting);
}

/* A span over which the curve stands still costs no time: jump over it within this period. */
static void skip_stationary_spans(nurbs_plugin_instance* self, uint32_t* flags) {
  const size_t n = self->curve.point_count - 1;
  while (self->span < n && self->stationary[self->span]) {
    self->u = self->curve.knots[self->span + 1];
    move_to(self, self->u);
    *flags |= kFlagSafeguard;
  }
}

/* du through the safeguards for degenerate points, each the built-in's (basic_interpolator.hpp). */
static double safeguarded(nurbs_plugin_instance* self, double du, double arc, uint32_t* flags) {
  const double *d1 = self->d[1], *d2 = self->d[2];
  const double speed2 = dot3(d1, d1), speed = sqrt(speed2);
  /* Eq. 10 is du = (V T / |C'|)(1 - y), y = V T <C',C''> / (2 |C'|^3); past y = 1/2 the series is
   * out of its range and the arc model it inverts is solved: du = (V T / |C'|) 2 / (1 + sqrt(1 + 4 y)). */
  const double first_order = arc / speed;
  if (du < 0.5 * first_order && isfinite(first_order) && first_order > 0.0) {
    const double y = arc * dot3(d1, d2) / (2.0 * speed2 * speed);
    *flags |= kFlagSafeguard;
    du = 2.0 * first_order / (1.0 + sqrt(1.0 + 4.0 * y));
  }
  /* Where |C'| -> 0 the step is capped by the arc's leading term: s ~ |C''| du^2 / 2, so
   * du <= sqrt(2 V T / |C''|); with C'' = 0 too, s ~ |C'''| du^3 / 6, du = cbrt(6 V T / |C'''|). */
  const int usable = isfinite(du) && du > 0.0;
  const double accel2 = dot3(d2, d2);
  if (usable && !(du * du * du * du * accel2 > 4.0 * arc * arc)) return du;
  *flags |= kFlagSafeguard;
  if (accel2 > 0.0) return sqrt(2.0 * arc / sqrt(accel2));
  if (usable) return du;
  evaluate(self, self->u, self->span, 3);
  const double jerk = sqrt(dot3(self->d[3], self->d[3]));
  if (jerk > 0.0) return cbrt(6.0 * arc / jerk);
  return self->curve.knots[self->span + 1] - self->u; /* C', C'', C''' all 0 (p > 3): to the span's end */
}

/* The blossom of span s's homogeneous piece at (t[0], ..., t[p-1]): de Boor's triangle on the
 * weighted points with argument t[r-1] at level r (symmetric and affine in each argument). */
static void blossom(const nurbs_plugin_curve* c, size_t s, const double* t, double out[4]) {
  const int p = c->degree;
  double q[kMaxOrder][4];
  for (int j = 0; j <= p; ++j) {
    const size_t i = s - (size_t)p + (size_t)j;
    const double w = c->weights[i];
    for (int x = 0; x < 3; ++x) q[j][x] = w * c->points[3 * i + (size_t)x];
    q[j][3] = w;
  }
  for (int r = 1; r <= p; ++r)
    for (int j = p; j >= r; --j) {
      const size_t i = s - (size_t)p + (size_t)j;
      const double alpha = (t[r - 1] - c->knots[i]) / (c->knots[i + (size_t)(p + 1 - r)] - c->knots[i]);
      for (int x = 0; x < 4; ++x) q[j][x] = (1.0 - alpha) * q[j - 1][x] + alpha * q[j][x];
    }
  memcpy(out, q[p], sizeof q[p]);
}

/* An upper bound on the arc over [a, b]: the control polygons of the Bezier pieces on the spans
 * it touches (point i of a piece is the blossom at (a^(p-i), b^i); rational de Casteljau cuts
 * corners, so no polygon is shorter than its curve). */
static double arc_bound(const nurbs_plugin_instance* self, double a, double b) {
  const nurbs_plugin_curve* c = &self->curve;
  const int p = c->degree;
  const size_t n = c->point_count - 1;
  double total = 0.0, lo = a;
  for (size_t s = find_span(c, a); lo < b; ++s) {
    if (!(c->knots[s + 1] > c->knots[s])) continue;
    const double hi = (s < n && c->knots[s + 1] < b) ? c->knots[s + 1] : b;
    double t[kMaxOrder], prev[3] = {0, 0, 0};
    for (int i = 0; i <= p; ++i) {
      for (int k = 0; k < p; ++k) t[k] = k < p - i ? lo : hi;
      double q[4];
      blossom(c, s, t, q);
      const double point[3] = {q[0] / q[3], q[1] / q[3], q[2] / q[3]};
      if (i > 0) {
        const double e[3] = {point[0] - prev[0], point[1] - prev[1], point[2] - prev[2]};
        total += sqrt(dot3(e, e));
      }
      memcpy(prev, point, sizeof prev);
    }
    lo = hi;
    if (s == n) break;
  }
  return total;
}

/* u_next halved towards u until its arc bound is at most longest (2 V T); where that fell below
 * V T (the motion crowded at the step's far end), bisected between the last two steps until the
 * bound is between V T and longest. Stops at the resolution of u; leaves the state at the end. */
static double bounded_step(nurbs_plugin_instance* self, double u_next, double longest, uint32_t* flags) {
  *flags |= kFlagSafeguard;
  const int was_last = self->finished;
  double too_long = u_next, within = u_next;
  int found = 0;
  for (int i = 0; i < kMaxStepHalvings && !found; ++i) {
    const double half = self->u + (too_long - self->u) * 0.5;
    if (!(half > self->u && half < too_long)) { /* one ulp of u already covers more: nothing shorter */
      *flags |= NURBS_PLUGIN_FLAG_PARAMETER_RESOLUTION;
      break;
    }
    if (arc_bound(self, self->u, half) > longest)
      too_long = half;
    else
      within = half, found = 1;
  }
  if (!found) within = too_long;
  const double nominal = longest / kMaxPeriodArcFactor;
  double arc = found ? arc_bound(self, self->u, within) : nominal;
  for (int i = 0; i < kMaxStepHalvings && arc < nominal; ++i) {
    const double mid = within + (too_long - within) * 0.5;
    if (!(mid > within && mid < too_long)) break;
    const double arc_mid = arc_bound(self, self->u, mid);
    if (arc_mid > longest)
      too_long = mid;
    else
      within = mid, arc = arc_mid;
  }
  self->finished = was_last && within == u_next;
  move_to(self, within);
  return within;
}

/* The planner's law is over and the tool is short of u_end by eq. 10's rounding of the arc:
 * the last period closes it. */
static int finish_plan(nurbs_plugin_instance* self, nurbs_plugin_period* out) {
  double from[3];
  memcpy(from, self->d[0], sizeof from);
  move_to(self, self->u_end);
  const double gap[3] = {self->d[0][0] - from[0], self->d[0][1] - from[1], self->d[0][2] - from[2]};
  self->u = self->u_end;
  self->finished = 1;
  ++self->k;
  out->u_end = self->u_end;
  memcpy(out->position, self->d[0], sizeof out->position);
  out->feed_mm_s = sqrt(dot3(gap, gap)) / self->settings.period_s;
  out->status = NURBS_PLUGIN_LAST;
  out->flags = kFlagSafeguard;
  return 0;
}

static int step(nurbs_plugin_instance* self, nurbs_plugin_period* out) {
  uint32_t flags = 0;
  out->u_start = self->u;
  if (self->finished) {
    memcpy(out->position, self->d[0], sizeof out->position);
    out->u_end = self->u;
    out->feed_mm_s = 0.0;
    out->status = NURBS_PLUGIN_FINISHED;
    out->flags = 0;
    return 0;
  }
  const int guarded = self->variant == kSafeguarded || self->variant == kScurve;
  if (guarded) skip_stationary_spans(self, &flags);
  const double T = self->settings.period_s;
  double feed = self->settings.feed_mm_s;
  if (self->variant == kDrifting && self->k > 100) feed *= pow(1.01, (double)(self->k - 100));
  if (self->variant == kScurve) { /* the law's mean feed over the period: (s(t + T) - s(t)) / T */
    const double t = (double)self->k * T;
    feed = (scurve_position(&self->law, t + T) - scurve_position(&self->law, t)) / T;
    if (!(t < self->law.duration) || !(feed > 0)) return finish_plan(self, out);
  }
  const double *d1 = self->d[1], *d2 = self->d[2];
  const double speed2 = dot3(d1, d1);
  const double s = feed * T; /* V T, mm */
  /* Eq. 10: du = V T / |C'| - (V T)^2 <C', C''> / (2 |C'|^4). */
  double du = s / sqrt(speed2) - s * s * dot3(d1, d2) / (2.0 * speed2 * speed2);
  if (guarded) du = safeguarded(self, du, s, &flags);
  double u_next = self->u + du;
  if (self->variant == kScurve) u_next = follow_arc(self, u_next, s);
  if (guarded && !(u_next > self->u) && du > 0.0) { /* below u's resolution: one ulp */
    u_next = nextafter(self->u, INFINITY);
    flags |= NURBS_PLUGIN_FLAG_PARAMETER_RESOLUTION;
  }
  const double snap = fmax(self->end_snap, du * kTailMerge);
  out->status = NURBS_PLUGIN_FULL;
  if (!(u_next < self->u_end - snap)) {
    u_next = self->u_end;
    self->finished = 1;
    out->status = NURBS_PLUGIN_LAST;
  }
  move_to(self, u_next);
  const double longest = kMaxPeriodArcFactor * s;
  /* A step that misjudged its arc is shortened; the planner's arc is its law's (follow_arc). */
  if (guarded && self->variant != kScurve &&
      arc_bound(self, self->u, u_next) > longest) { /* a step that misjudged its arc: shortened */
    u_next = bounded_step(self, u_next, longest, &flags);
    if (!self->finished) out->status = NURBS_PLUGIN_FULL;
  }
  self->u = u_next;
  ++self->k;
  out->u_end = u_next;
  memcpy(out->position, self->d[0], sizeof out->position);
  out->feed_mm_s = feed;
  out->flags = flags;
  return 0;
}

static void destroy(nurbs_plugin_instance* self) {
  if (self) free(self->stationary);
  free(self);
}

static const nurbs_plugin_api kInterpolators[] = {
    {NURBS_PLUGIN_ABI_VERSION, "c-taylor2", create_safeguarded, step, reset, destroy, NURBS_PLUGIN_CONSTANT_FEED, 0},
    {NURBS_PLUGIN_ABI_VERSION, "c-taylor2-bare", create_bare, step, reset, destroy, NURBS_PLUGIN_CONSTANT_FEED, 0},
    {NURBS_PLUGIN_ABI_VERSION, "taylor2-drifting", create_drifting, step, reset, destroy, NURBS_PLUGIN_CONSTANT_FEED,
     0},
    {NURBS_PLUGIN_ABI_VERSION, "c-taylor2-scurve", create_scurve, step, reset, destroy, NURBS_PLUGIN_PLANNER,
     NURBS_PLUGIN_KEEPS_ACCEL | NURBS_PLUGIN_KEEPS_JERK | NURBS_PLUGIN_KEEPS_END_FEEDS},
};

NURBS_PLUGIN_EXPORT const nurbs_plugin_api* nurbs_plugin_entry(const char* name) {
  if (!name) return &kInterpolators[0];
  for (size_t i = 0; i < sizeof kInterpolators / sizeof kInterpolators[0]; ++i)
    if (strcmp(name, kInterpolators[i].name) == 0) return &kInterpolators[i];
  return NULL;
}
