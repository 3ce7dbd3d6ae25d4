/* A plug-in in plain C: the paper's second-order Taylor update (eq. 10) at the commanded feed,
 * over its own rational de Boor evaluation (Piegl & Tiller A2.2, A2.3 and eq. 4.8). It shares
 * no code with the suite: nurbs-verify measures it like the built-in taylor2, which it follows
 * period for period on ordinary curves (it has none of the built-in's safeguards for degenerate
 * points, so it is a door, not a replacement).
 *
 * Built against the installed package: find_package(nurbs_interp) gives nurbs::plugin_abi.
 * Also exports "taylor2-drifting", a copy whose planned feed creeps upwards by 1 % a period
 * after period 100 (plugin:PATH.so:taylor2-drifting), for the suite's tests. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nurbs_interp/plugin.h"

enum { kMaxOrder = 16 }; /* degree <= 15, the suite's kMaxDegree */

struct nurbs_plugin_instance {
  nurbs_plugin_curve curve;
  nurbs_plugin_settings settings;
  int drifting;
  long k; /* periods done */
  double u, u_begin, u_end, end_snap;
  double d[3][3]; /* C, C', C'' at u */
  int finished;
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

/* Basis functions and their first two derivatives at u in span s (A2.3). */
static void basis_derivatives(const nurbs_plugin_curve* c, size_t s, double u, double ders[3][kMaxOrder]) {
  const int p = c->degree;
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
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= 2; ++k) {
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
  for (int k = 1, f = p; k <= 2; ++k, f *= p - k + 1)
    for (int j = 0; j <= p; ++j) ders[k][j] *= f;
}

/* C, C', C'' of the rational curve at u: homogeneous derivatives, then eq. 4.8. */
static void evaluate(nurbs_plugin_instance* self, double u) {
  const nurbs_plugin_curve* c = &self->curve;
  const size_t s = find_span(c, u), p = (size_t)c->degree;
  double ders[3][kMaxOrder], A[3][3] = {{0}}, w[3] = {0};
  basis_derivatives(c, s, u, ders);
  for (size_t j = 0; j <= p; ++j) {
    const size_t i = s - p + j;
    const double wi = c->weights[i];
    for (int k = 0; k < 3; ++k) {
      w[k] += ders[k][j] * wi;
      for (int x = 0; x < 3; ++x) A[k][x] += ders[k][j] * wi * c->points[3 * i + (size_t)x];
    }
  }
  for (int x = 0; x < 3; ++x) {
    const double C = A[0][x] / w[0];
    const double C1 = (A[1][x] - w[1] * C) / w[0];
    self->d[0][x] = C;
    self->d[1][x] = C1;
    self->d[2][x] = (A[2][x] - 2.0 * w[1] * C1 - w[2] * C) / w[0];
  }
}

static void reset(nurbs_plugin_instance* self) {
  self->u = self->u_begin;
  self->k = 0;
  self->finished = 0;
  evaluate(self, self->u);
}

static nurbs_plugin_instance* create(const nurbs_plugin_curve* curve, const nurbs_plugin_settings* settings,
                                     char* error, size_t error_size, int drifting) {
  if (curve->degree < 1 || curve->degree >= kMaxOrder) {
    snprintf(error, error_size, "degree %d: this plug-in takes 1 to %d", curve->degree, kMaxOrder - 1);
    return NULL;
  }
  nurbs_plugin_instance* self = calloc(1, sizeof *self);
  if (!self) {
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  self->curve = *curve;
  self->settings = *settings;
  self->drifting = drifting;
  self->u_begin = curve->knots[curve->degree];
  self->u_end = curve->knots[curve->point_count];
  /* Steps landing within this of u_end finish the curve (8 ulps of its scale), or within 1e-9
   * of the step: the built-in's rule, so both end on the same period. */
  const double scale = fmax(fabs(self->u_end), self->u_end - self->u_begin);
  self->end_snap = 8.0 * 2.220446049250313e-16 * scale;
  reset(self);
  return self;
}

static nurbs_plugin_instance* create_taylor2(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s, char* e,
                                             size_t n) {
  return create(c, s, e, n, 0);
}

static nurbs_plugin_instance* create_drifting(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s, char* e,
                                              size_t n) {
  return create(c, s, e, n, 1);
}

static int step(nurbs_plugin_instance* self, nurbs_plugin_period* out) {
  out->u_start = self->u;
  out->flags = 0;
  if (self->finished) {
    memcpy(out->position, self->d[0], sizeof out->position);
    out->u_end = self->u;
    out->feed_mm_s = 0.0;
    out->status = NURBS_PLUGIN_FINISHED;
    return 0;
  }
  double feed = self->settings.feed_mm_s;
  if (self->drifting && self->k > 100) feed *= pow(1.01, (double)(self->k - 100));
  const double *d1 = self->d[1], *d2 = self->d[2];
  const double speed2 = d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2];
  const double dot12 = d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2];
  const double s = feed * self->settings.period_s; /* V T, mm */
  /* Eq. 10: du = V T / |C'| - (V T)^2 <C', C''> / (2 |C'|^4). */
  const double du = s / sqrt(speed2) - s * s * dot12 / (2.0 * speed2 * speed2);
  double u_next = self->u + du;
  const double snap = fmax(self->end_snap, du * 1e-9);
  out->status = NURBS_PLUGIN_FULL;
  if (!(u_next < self->u_end - snap)) {
    u_next = self->u_end;
    self->finished = 1;
    out->status = NURBS_PLUGIN_LAST;
  }
  evaluate(self, u_next);
  self->u = u_next;
  ++self->k;
  out->u_end = u_next;
  memcpy(out->position, self->d[0], sizeof out->position);
  out->feed_mm_s = feed;
  return 0;
}

static void destroy(nurbs_plugin_instance* self) { free(self); }

static const nurbs_plugin_api kTaylor2 = {NURBS_PLUGIN_ABI_VERSION, "c-taylor2", create_taylor2, step, reset, destroy};
static const nurbs_plugin_api kDrifting = {
    NURBS_PLUGIN_ABI_VERSION, "taylor2-drifting", create_drifting, step, reset, destroy};

NURBS_PLUGIN_EXPORT const nurbs_plugin_api* nurbs_plugin_entry(const char* name) {
  if (!name || strcmp(name, kTaylor2.name) == 0) return &kTaylor2;
  if (strcmp(name, kDrifting.name) == 0) return &kDrifting;
  return NULL;
}
