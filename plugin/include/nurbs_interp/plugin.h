/* The plug-in ABI of nurbs-interp: an interpolator compiled by its user, loaded at run time by
 * nurbs-verify, nurbs-stress and nurbs-bench (--plugin PATH.so[:NAME]) and measured like the
 * suite's own variants.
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

/* Raised whenever a struct below grows or changes meaning. Version 2 appended fields to each
 * struct (marked "ABI 2"); the suite loads plug-ins of every version from
 * NURBS_PLUGIN_ABI_OLDEST on, reads of a version-1 table only its version-1 fields, and refuses
 * any other version by name. */
#define NURBS_PLUGIN_ABI_VERSION 2
#define NURBS_PLUGIN_ABI_OLDEST 1

/* The curve, read-only for the plug-in's whole life (the suite keeps it alive until destroy). */
typedef struct nurbs_plugin_curve {
  int degree;            /* p >= 1 */
  size_t knot_count;     /* n + p + 2 for n + 1 control points; clamped (p + 1 equal at each end) */
  const double* knots;   /* non-decreasing */
  size_t point_count;    /* n + 1 */
  const double* points;  /* point_count x 3: x, y, z of each control point, mm */
  const double* weights; /* point_count, each > 0 */
} nurbs_plugin_curve;

/* The run's settings; a limit of 0 is "not given". A limit is given only to a planner that
 * keeps it (nurbs_plugin_api.keeps); the others see 0. */
typedef struct nurbs_plugin_settings {
  double feed_mm_s;       /* commanded feed V_c, > 0 */
  double period_s;        /* interpolation period T, > 0 */
  double chord_tol_mm;    /* chord tolerance e_max, or 0 */
  double max_accel_mm_s2; /* tangential acceleration limit, or 0 */
  double max_jerk_mm_s3;  /* tangential jerk limit, or 0 */
  /* ABI 2: */
  double max_normal_accel_mm_s2; /* normal acceleration limit, V^2 / rho <= it, or 0 */
  double start_feed_mm_s;        /* the feed at the curve's start, 0 from rest */
  double end_feed_mm_s;          /* the feed at its end, 0 to rest */
} nurbs_plugin_settings;

/* What a period is, as the suite's own variants say it. */
typedef enum nurbs_plugin_status {
  NURBS_PLUGIN_FULL = 0,    /* an ordinary period */
  NURBS_PLUGIN_LAST = 1,    /* the period that lands on the curve's end (often partial) */
  NURBS_PLUGIN_FINISHED = 2 /* called after the end: no motion */
} nurbs_plugin_status;

/* Bytes of a period's message, its NUL included. */
#define NURBS_PLUGIN_MESSAGE_SIZE 160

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
  /* ABI 2: one line the plug-in may write, NUL-terminated (the suite empties it before each call):
   * why step() returned nonzero, or a note on the period. The suite reports it with the period
   * (a run's first gates::kPluginKeptMessages, and how many there were). */
  char message[NURBS_PLUGIN_MESSAGE_SIZE];
} nurbs_plugin_period;

/* flags: the step is one unit in the last place of u, the shortest there is, so the suite does
 * not hold its chord to the 3 V T a period may cover (a huge |C'| over a tiny knot span). The
 * built-ins' kFlagParameterResolution; other bits are the plug-in's and only counted. */
#define NURBS_PLUGIN_FLAG_PARAMETER_RESOLUTION (1u << 3)

typedef struct nurbs_plugin_instance nurbs_plugin_instance; /* the plug-in's own state */

/* ABI 2: what an interpolator is. A constant-feed update moves each period by about V_c T
 * (eq. 10); a planner follows a time law of its own and is held to the built-in lookahead's
 * rules: every limit it keeps, the start and end feeds, a feed that may be 0 at the ends. */
typedef enum nurbs_plugin_kind { NURBS_PLUGIN_CONSTANT_FEED = 0, NURBS_PLUGIN_PLANNER = 1 } nurbs_plugin_kind;

/* ABI 2: the limits a planner keeps (nurbs_plugin_api.keeps): the suite hands it these, and
 * only these, and measures its run against them. */
#define NURBS_PLUGIN_KEEPS_ACCEL (1u << 0)        /* max_accel_mm_s2 */
#define NURBS_PLUGIN_KEEPS_JERK (1u << 1)         /* max_jerk_mm_s3 */
#define NURBS_PLUGIN_KEEPS_NORMAL_ACCEL (1u << 2) /* max_normal_accel_mm_s2 */
#define NURBS_PLUGIN_KEEPS_END_FEEDS (1u << 3)    /* start_feed_mm_s and end_feed_mm_s */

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
  /* ABI 2: */
  int32_t kind;   /* a nurbs_plugin_kind */
  uint32_t keeps; /* a planner's NURBS_PLUGIN_KEEPS_* bits; 0 for a constant-feed update */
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
