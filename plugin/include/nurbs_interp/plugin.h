/* The plug-in ABI of nurbs-interp: an interpolator compiled by its user, loaded at run time by
 * nurbs-verify (--variant plugin:PATH.so[:NAME]) and measured like the suite's own variants.
 * C99, no C++ types; every length in mm, every time in s, every speed in mm/s.
 *
 * A plug-in is a shared library exporting one symbol:
 *
 *     const nurbs_plugin_api* nurbs_plugin_entry(const char* name);
 *
 * returning a static table whose abi_version is NURBS_PLUGIN_ABI_VERSION: its default
 * interpolator for name == NULL, the one called `name` (plugin:PATH.so:NAME) or NULL if it has
 * none of that name. The suite calls
 * create() once per run, step() once per servo period until a period says
 * NURBS_PLUGIN_FINISHED (or a cap derived from the curve's length is reached), then destroy().
 * The suite never allocates for a call to step(); a plug-in should not either (every tool counts
 * the plug-in's heap allocations during step, malloc's included, and reports them as their own
 * figure, apart from the geometric verdict). */
#ifndef NURBS_INTERP_PLUGIN_H
#define NURBS_INTERP_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Raised whenever a struct below changes layout or meaning; a plug-in built for another
 * version is refused by name. */
#define NURBS_PLUGIN_ABI_VERSION 1

/* The curve, read-only for the plug-in's whole life (the suite keeps it alive until destroy). */
typedef struct nurbs_plugin_curve {
  int degree;            /* p >= 1 */
  size_t knot_count;     /* n + p + 2 for n + 1 control points; clamped (p + 1 equal at each end) */
  const double* knots;   /* non-decreasing */
  size_t point_count;    /* n + 1 */
  const double* points;  /* point_count x 3: x, y, z of each control point, mm */
  const double* weights; /* point_count, each > 0 */
} nurbs_plugin_curve;

/* The run's settings; a limit of 0 is "not given". */
typedef struct nurbs_plugin_settings {
  double feed_mm_s;       /* commanded feed V_c, > 0 */
  double period_s;        /* interpolation period T, > 0 */
  double chord_tol_mm;    /* chord tolerance e_max, or 0 */
  double max_accel_mm_s2; /* tangential acceleration limit, or 0 */
  double max_jerk_mm_s3;  /* tangential jerk limit, or 0 */
} nurbs_plugin_settings;

/* What a period is, as the suite's own variants say it. */
typedef enum nurbs_plugin_status {
  NURBS_PLUGIN_FULL = 0,    /* an ordinary period */
  NURBS_PLUGIN_LAST = 1,    /* the period that lands on the curve's end (often partial) */
  NURBS_PLUGIN_FINISHED = 2 /* called after the end: no motion */
} nurbs_plugin_status;

/* One period, filled by step(). */
typedef struct nurbs_plugin_period {
  double u_start, u_end; /* the parameter before and after the period */
  double position[3];    /* the commanded position C(u_end), mm */
  double feed_mm_s;      /* the feed V_k the period was planned with, mm/s: a constant-feed update's
                          * V_k; a time law's mean over the period, (s(t_k+1) - s(t_k)) / T, as the
                          * built-in lookahead reports it. Held to (0, V_c] within the rounding of
                          * that mean (nurbs_verify::gates::kStressFeedRelTol). */
  int32_t status;        /* a nurbs_plugin_status */
  uint32_t flags;        /* safeguard bits, 0 if none: NURBS_PLUGIN_FLAG_* or the plug-in's own */
} nurbs_plugin_period;

/* flags: the step is one unit in the last place of u, the shortest there is, so the suite does
 * not hold its chord to the 3 V T a period may cover (a huge |C'| over a tiny knot span). The
 * built-ins' kFlagParameterResolution; other bits are the plug-in's and only counted. */
#define NURBS_PLUGIN_FLAG_PARAMETER_RESOLUTION (1u << 3)

typedef struct nurbs_plugin_instance nurbs_plugin_instance; /* the plug-in's own state */

typedef struct nurbs_plugin_api {
  int abi_version;  /* NURBS_PLUGIN_ABI_VERSION */
  const char* name; /* the interpolator's name, as outputs show it */
  /* A new interpolator at the start of the curve, or NULL with a one-line reason written into
   * error (at most error_size bytes, NUL-terminated). */
  nurbs_plugin_instance* (*create)(const nurbs_plugin_curve* curve, const nurbs_plugin_settings* settings, char* error,
                                   size_t error_size);
  /* The next period; returns 0, or nonzero for a failure the plug-in detects itself. */
  int (*step)(nurbs_plugin_instance* self, nurbs_plugin_period* out);
  /* Back to the start of the curve, with the same settings. */
  void (*reset)(nurbs_plugin_instance* self);
  void (*destroy)(nurbs_plugin_instance* self);
} nurbs_plugin_api;

/* Marks the entry's definition exported, also under -fvisibility=hidden. */
#if defined(__GNUC__)
#define NURBS_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define NURBS_PLUGIN_EXPORT
#endif

/* The one symbol a plug-in exports. */
typedef const nurbs_plugin_api* (*nurbs_plugin_entry_fn)(const char* name);
#define NURBS_PLUGIN_ENTRY_SYMBOL "nurbs_plugin_entry"

#ifdef __cplusplus
}
#endif

#endif /* NURBS_INTERP_PLUGIN_H */
