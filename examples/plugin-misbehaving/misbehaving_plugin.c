/* A plug-in that misbehaves on purpose, one way per name (plugin:PATH.so:NAME), for the suite's
 * tests: each must be caught with its exit code and a message naming the period. Every one moves
 * along the curve's parameter at a constant du that makes about 200 periods, so C(u) is needed
 * only where a name asks for a position (it takes the first control point then).
 *   backwards   u goes back once, at period 50
 *   nan         the position is NaN at period 50
 *   crash       dereferences NULL at period 50 (run it under --isolate)
 *   never-ends  stops advancing at period 50
 *   off-curve   every position 0.01 mm off the curve (it returns the control polygon's points)
 *   refuses     create() fails with a message
 *   old-abi     declares ABI version 0
 *   allocates   mallocs and frees a block in every period (nurbs-bench counts it) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nurbs_interp/plugin.h"

struct nurbs_plugin_instance {
  nurbs_plugin_curve curve;
  const char* mode;
  long k;
  double u, u_begin, u_end;
};

static nurbs_plugin_instance* create_named(const nurbs_plugin_curve* c, const char* mode, char* error, size_t n) {
  if (strcmp(mode, "refuses") == 0) {
    snprintf(error, n, "this interpolator refuses every curve (degree %d, %zu points)", c->degree, c->point_count);
    return NULL;
  }
  nurbs_plugin_instance* self = calloc(1, sizeof *self);
  self->curve = *c;
  self->mode = mode;
  self->u_begin = self->u = c->knots[c->degree];
  self->u_end = c->knots[c->point_count];
  return self;
}

#define MODE(NAME, FN)                                                                                               \
  static nurbs_plugin_instance* FN(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s, char* e, size_t n) { \
    (void)s;                                                                                                         \
    return create_named(c, NAME, e, n);                                                                              \
  }
MODE("backwards", create_backwards)
MODE("nan", create_nan)
MODE("crash", create_crash)
MODE("never-ends", create_never_ends)
MODE("off-curve", create_off_curve)
MODE("refuses", create_refuses)
MODE("old-abi", create_old_abi)
MODE("allocates", create_allocates)

static int step(nurbs_plugin_instance* self, nurbs_plugin_period* out) {
  const double du = (self->u_end - self->u_begin) / 200.0;
  out->u_start = self->u;
  out->flags = 0;
  out->feed_mm_s = 1.0;
  double u_next = self->u + du;
  if (self->k == 50 && strcmp(self->mode, "backwards") == 0) u_next = self->u - du;
  if (self->k >= 50 && strcmp(self->mode, "never-ends") == 0) u_next = self->u;
  if (self->k == 50 && strcmp(self->mode, "crash") == 0) {
    volatile int* nowhere = NULL;
    *nowhere = 1;
  }
  if (strcmp(self->mode, "allocates") == 0) {
    char* volatile block = malloc(64);
    free(block);
  }
  out->status = NURBS_PLUGIN_FULL;
  if (u_next >= self->u_end) {
    u_next = self->u_end;
    out->status = NURBS_PLUGIN_LAST;
  }
  const size_t i = (size_t)(self->k % (long)self->curve.point_count);
  for (int x = 0; x < 3; ++x) out->position[x] = self->curve.points[3 * i + (size_t)x] + 0.01;
  if (self->k == 50 && strcmp(self->mode, "nan") == 0) out->position[1] = NAN;
  out->u_end = u_next;
  self->u = u_next;
  ++self->k;
  return 0;
}

static void reset(nurbs_plugin_instance* self) {
  self->u = self->u_begin;
  self->k = 0;
}

static void destroy(nurbs_plugin_instance* self) { free(self); }

#define API(VAR, VERSION, NAME, CREATE) \
  static const nurbs_plugin_api VAR = {VERSION, NAME, CREATE, step, reset, destroy};
API(kBackwards, NURBS_PLUGIN_ABI_VERSION, "backwards", create_backwards)
API(kNan, NURBS_PLUGIN_ABI_VERSION, "nan", create_nan)
API(kCrash, NURBS_PLUGIN_ABI_VERSION, "crash", create_crash)
API(kNeverEnds, NURBS_PLUGIN_ABI_VERSION, "never-ends", create_never_ends)
API(kOffCurve, NURBS_PLUGIN_ABI_VERSION, "off-curve", create_off_curve)
API(kRefuses, NURBS_PLUGIN_ABI_VERSION, "refuses", create_refuses)
API(kOldAbi, 0, "old-abi", create_old_abi)
API(kAllocates, NURBS_PLUGIN_ABI_VERSION, "allocates", create_allocates)

NURBS_PLUGIN_EXPORT const nurbs_plugin_api* nurbs_plugin_entry(const char* name) {
  const nurbs_plugin_api* all[] = {&kBackwards, &kNan,     &kCrash,  &kNeverEnds,
                                   &kOffCurve,  &kRefuses, &kOldAbi, &kAllocates};
  if (!name) return &kOffCurve;
  for (size_t i = 0; i < sizeof all / sizeof all[0]; ++i)
    if (strcmp(name, all[i]->name) == 0) return all[i];
  return NULL;
}
