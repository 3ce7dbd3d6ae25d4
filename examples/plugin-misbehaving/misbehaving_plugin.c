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
 *   allocates   mallocs and frees a block in every period (nurbs-bench counts it)
 *   stops-short says LAST at period 100, halfway along the parameter
 *   finishes    says FINISHED at once: no period at all
 *   hangs       never returns from step() at period 50
 *   exits       calls exit(0) in step() at period 50
 *   as-taylor2  is named "taylor2", like a built-in variant
 *   bad-name    is named with a '/' and a newline
 *   says-why    returns 7 from step() at period 50, saying why in the period's message (ABI 2)
 *   chatty      prints a line on stdout every period and notes every 50th in its message
 *   abi-1       declares ABI version 1 (no kind, no message): loads and runs as before
 *   hogs        asks create() for 10 GiB (untouched) and refuses the run if it gets none
 *   leaps       a planner (keeping A and the end feeds) that crosses the curve in 2 periods at
 *               the commanded feed: 100 V T a period on the paper curve
 *   flies       a planner (keeping A and the end feeds) at the commanded feed from its first
 *               period, whatever its start feed
 *   flags-ulp   half the domain a period, each flagged NURBS_PLUGIN_FLAG_PARAMETER_RESOLUTION
 *   forks       forks at period 50; the child prints a line, holds every descriptor for 3 s, exits
 *   wanders     changes the working directory to / at period 50
 *   sticks      runs as off-curve, but destroy() never returns
 *   slow        sleeps 200 ms in every step(): each call is quick enough, the run is not
 * Built as libloud.so (LOUD_OUTSIDE_CALLS), it also prints from a constructor, from its entry and
 * from a thread of its own (50 lines, one a millisecond), outside every call.
 * One X(selector, name, ABI version, kind) line per interpolator; the selector is what PATH.so:NAME
 * picks, the name what the interpolator calls itself. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef LOUD_OUTSIDE_CALLS
#include <pthread.h>
#endif

#include "nurbs_interp/plugin.h"

struct nurbs_plugin_instance {
  nurbs_plugin_curve curve;
  const char* mode;
  long k;
  double u, u_begin, u_end;
  double feed_mm_s; /* the commanded feed */
};

static nurbs_plugin_instance* create_named(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s,
                                           const char* mode, char* error, size_t n) {
  if (strcmp(mode, "refuses") == 0) {
    snprintf(error, n, "this interpolator refuses every curve (degree %d, %zu points)", c->degree, c->point_count);
    return NULL;
  }
  if (strcmp(mode, "hogs") == 0) {
    void* volatile hoard = malloc((size_t)10 << 30);
    if (!hoard) {
      snprintf(error, n, "could not allocate 10 GiB");
      return NULL;
    }
    free(hoard);
  }
  nurbs_plugin_instance* self = calloc(1, sizeof *self);
  self->curve = *c;
  self->mode = mode;
  self->u_begin = self->u = c->knots[c->degree];
  self->u_end = c->knots[c->point_count];
  self->feed_mm_s = s->feed_mm_s;
  return self;
}

#define MISBEHAVIOURS(X)                                                              \
  X(backwards, "backwards", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)     \
  X(nan, "nan", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)                 \
  X(crash, "crash", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)             \
  X(never_ends, "never-ends", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)   \
  X(off_curve, "off-curve", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)     \
  X(refuses, "refuses", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)         \
  X(old_abi, "old-abi", 0, NURBS_PLUGIN_CONSTANT_FEED)                                \
  X(allocates, "allocates", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)     \
  X(stops_short, "stops-short", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED) \
  X(finishes, "finishes", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)       \
  X(hangs, "hangs", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)             \
  X(exits, "exits", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)             \
  X(as_taylor2, "as-taylor2", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)   \
  X(bad_name, "bad-name", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)       \
  X(says_why, "says-why", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)       \
  X(chatty, "chatty", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)           \
  X(abi_1, "abi-1", 1, NURBS_PLUGIN_CONSTANT_FEED)                                    \
  X(hogs, "hogs", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)               \
  X(leaps, "leaps", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_PLANNER)                   \
  X(flies, "flies", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_PLANNER)                   \
  X(flags_ulp, "flags-ulp", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)     \
  X(forks, "forks", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)             \
  X(wanders, "wanders", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)         \
  X(sticks, "sticks", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)           \
  X(slow, "slow", NURBS_PLUGIN_ABI_VERSION, NURBS_PLUGIN_CONSTANT_FEED)

#define CREATE(ID, SELECTOR, ABI, KIND)                                                                           \
  static nurbs_plugin_instance* create_##ID(const nurbs_plugin_curve* c, const nurbs_plugin_settings* s, char* e, \
                                            size_t n) {                                                           \
    return create_named(c, s, SELECTOR, e, n);                                                                    \
  }
MISBEHAVIOURS(CREATE)

static int step(nurbs_plugin_instance* self, nurbs_plugin_period* out) {
  const int halves = strcmp(self->mode, "leaps") == 0 || strcmp(self->mode, "flags-ulp") == 0;
  const double du = (self->u_end - self->u_begin) / (halves ? 2.0 : 200.0);
  out->u_start = self->u;
  out->flags = strcmp(self->mode, "flags-ulp") == 0 ? NURBS_PLUGIN_FLAG_PARAMETER_RESOLUTION : 0;
  out->feed_mm_s = halves || strcmp(self->mode, "flies") == 0 ? self->feed_mm_s : 1.0;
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
  if (self->k == 50 && strcmp(self->mode, "hangs") == 0)
    for (volatile int forever = 1; forever;) {
    }
  if (self->k == 50 && strcmp(self->mode, "exits") == 0) exit(0);
  if (self->k == 50 && strcmp(self->mode, "forks") == 0 && fork() == 0) {
    printf("forks: the child of period 50\n");
    fflush(stdout);
    sleep(3);
    _exit(0);
  }
  if (self->k == 50 && strcmp(self->mode, "wanders") == 0 && chdir("/") != 0) return 5;
  if (strcmp(self->mode, "slow") == 0) usleep(200000);
  if (self->k == 50 && strcmp(self->mode, "says-why") == 0) {
    snprintf(out->message, sizeof out->message, "the span at u = %g has no tangent", self->u);
    return 7;
  }
  if (strcmp(self->mode, "chatty") == 0) {
    printf("chatty: period %ld at u = %g\n", self->k, self->u);
    if (self->k % 50 == 0) snprintf(out->message, sizeof out->message, "period %ld: still here", self->k);
  }
  out->status = NURBS_PLUGIN_FULL;
  if (strcmp(self->mode, "finishes") == 0) {
    out->u_end = self->u;
    out->status = NURBS_PLUGIN_FINISHED;
    return 0;
  }
  if (u_next >= self->u_end || (self->k == 100 && strcmp(self->mode, "stops-short") == 0)) {
    if (u_next >= self->u_end) u_next = self->u_end;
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

static void destroy(nurbs_plugin_instance* self) {
  if (strcmp(self->mode, "sticks") == 0)
    for (volatile int forever = 1; forever;) {
    }
  free(self);
}

/* The name each interpolator calls itself: its selector, but for the two that misname themselves. */
static const char* own_name(const char* selector) {
  if (strcmp(selector, "as-taylor2") == 0) return "taylor2";
  if (strcmp(selector, "bad-name") == 0) return "bad/name\nsecond line";
  return selector;
}

#define SELECTOR(ID, SELECTOR, ABI, KIND) SELECTOR,
static const char* const kSelectors[] = {MISBEHAVIOURS(SELECTOR)};
#define TABLE(ID, SELECTOR, ABI, KIND) \
  {ABI,   NULL,    create_##ID, step,  \
   reset, destroy, KIND,        KIND ? NURBS_PLUGIN_KEEPS_ACCEL | NURBS_PLUGIN_KEEPS_END_FEEDS : 0},
static nurbs_plugin_api kApis[] = {MISBEHAVIOURS(TABLE)};

#ifdef LOUD_OUTSIDE_CALLS
static void* print_from_a_thread(void* unused) {
  (void)unused;
  for (int i = 0; i < 50; ++i) {
    printf("loud: thread line %d\n", i);
    fflush(stdout);
    usleep(1000);
  }
  return NULL;
}

__attribute__((constructor)) static void on_load(void) {
  printf("loud: loaded\n");
  pthread_t thread;
  if (pthread_create(&thread, NULL, print_from_a_thread, NULL) == 0) pthread_detach(thread);
}
#endif

NURBS_PLUGIN_EXPORT const nurbs_plugin_api* nurbs_plugin_entry(const char* name) {
#ifdef LOUD_OUTSIDE_CALLS
  printf("loud: entry asked for %s\n", name ? name : "its default");
#endif
  const size_t count = sizeof kApis / sizeof kApis[0];
  for (size_t i = 0; i < count; ++i) kApis[i].name = own_name(kSelectors[i]);
  if (!name) name = "off-curve";
  for (size_t i = 0; i < count; ++i)
    if (strcmp(name, kSelectors[i]) == 0) return &kApis[i];
  return NULL;
}
