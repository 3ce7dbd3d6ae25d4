/* A jerk-limited feed law over a path of length L, in plain C: from the start feed up to (at
 * most) the commanded one and down to the end feed, each change a symmetric S-curve under the
 * acceleration limit A and the jerk limit J (either 0: not limited). The planner of
 * taylor2_plugin.c ("c-taylor2-scurve") steps eq. 10 by this law's s(t + T) - s(t). */
#ifndef NURBS_PLUGIN_C_SCURVE_H
#define NURBS_PLUGIN_C_SCURVE_H

/* One change of feed from v_a to v_b: jerk phases of t_j, a constant-acceleration phase of t_a. */
typedef struct scurve_ramp {
  double v_a, v_b, t_j, t_a, a_peak, duration, distance;
} scurve_ramp;

typedef struct scurve {
  scurve_ramp up, down;
  double cruise_feed, cruise_time, duration, length;
} scurve;

/* Plans the law: 0, or -1 when the start and end feeds cannot both be kept over `length` (too
 * short a path for the change between them). */
int scurve_plan(scurve* law, double length, double start_feed, double feed, double end_feed, double accel, double jerk);

/* s(t), the distance travelled at time t, within [0, length]. */
double scurve_position(const scurve* law, double t);

#endif
