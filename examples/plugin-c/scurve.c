#include "scurve.h"

#include <math.h>

enum { kPeakBisections = 200 };

/* The change from v_a to v_b under A and J: a jerk-limited ramp when both are given (with a
 * constant-acceleration phase when |dv| >= A^2 / J), a trapezoid's when J is not, a pure jerk
 * ramp when A is not, an instant change when neither is. Its distance is (v_a + v_b) / 2 x its
 * duration: the ramp is symmetric in time about its middle. */
static scurve_ramp ramp(double v_a, double v_b, double accel, double jerk) {
  scurve_ramp r = {v_a, v_b, 0, 0, 0, 0, 0};
  const double dv = fabs(v_b - v_a);
  if (accel > 0 && jerk > 0) {
    if (dv >= accel * accel / jerk) {
      r.t_j = accel / jerk;
      r.t_a = dv / accel - r.t_j;
    } else {
      r.t_j = sqrt(dv / jerk);
    }
    r.a_peak = jerk * r.t_j;
  } else if (accel > 0) {
    r.t_a = dv / accel;
    r.a_peak = accel;
  } else if (jerk > 0) {
    r.t_j = sqrt(dv / jerk);
    r.a_peak = jerk * r.t_j;
  }
  r.duration = 2 * r.t_j + r.t_a;
  r.distance = 0.5 * (v_a + v_b) * r.duration;
  return r;
}

/* Distance covered tau into the ramp. */
static double ramp_position(const scurve_ramp* r, double tau) {
  const double sign = r->v_b >= r->v_a ? 1.0 : -1.0;
  const double jerk = r->t_j > 0 ? r->a_peak / r->t_j : 0.0;
  if (tau <= 0) return 0;
  if (tau >= r->duration) return r->distance;
  if (tau < r->t_j) return r->v_a * tau + sign * jerk * tau * tau * tau / 6.0;
  const double x1 = r->v_a * r->t_j + sign * jerk * r->t_j * r->t_j * r->t_j / 6.0;
  const double v1 = r->v_a + sign * 0.5 * jerk * r->t_j * r->t_j;
  if (tau < r->t_j + r->t_a) {
    const double t = tau - r->t_j;
    return x1 + v1 * t + sign * 0.5 * r->a_peak * t * t;
  }
  const double sigma = r->duration - tau; /* the last jerk phase, from the end */
  return r->distance - (r->v_b * sigma - sign * jerk * sigma * sigma * sigma / 6.0);
}

static double ramps_distance(double peak, double v0, double v1, double accel, double jerk) {
  return ramp(v0, peak, accel, jerk).distance + ramp(peak, v1, accel, jerk).distance;
}

int scurve_plan(scurve* law, double length, double start_feed, double feed, double end_feed, double accel,
                double jerk) {
  if (start_feed > feed || end_feed > feed) return -1;
  double peak = feed;
  if (ramps_distance(peak, start_feed, end_feed, accel, jerk) > length) {
    /* No cruise at the commanded feed: the highest peak whose two changes fit in the length. */
    double lo = fmax(start_feed, end_feed), hi = feed;
    if (ramps_distance(lo, start_feed, end_feed, accel, jerk) > length) return -1;
    for (int i = 0; i < kPeakBisections && hi - lo > 1e-12 * feed; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (ramps_distance(mid, start_feed, end_feed, accel, jerk) > length)
        hi = mid;
      else
        lo = mid;
    }
    peak = lo;
  }
  law->up = ramp(start_feed, peak, accel, jerk);
  law->down = ramp(peak, end_feed, accel, jerk);
  law->cruise_feed = peak;
  const double cruise = length - law->up.distance - law->down.distance;
  law->cruise_time = peak > 0 && cruise > 0 ? cruise / peak : 0.0;
  law->duration = law->up.duration + law->cruise_time + law->down.duration;
  law->length = length;
  return 0;
}

double scurve_position(const scurve* law, double t) {
  double s;
  if (t < law->up.duration)
    s = ramp_position(&law->up, t);
  else if (t < law->up.duration + law->cruise_time)
    s = law->up.distance + law->cruise_feed * (t - law->up.duration);
  else
    s = law->up.distance + law->cruise_feed * law->cruise_time +
        ramp_position(&law->down, t - law->up.duration - law->cruise_time);
  return fmin(fmax(s, 0.0), law->length);
}
