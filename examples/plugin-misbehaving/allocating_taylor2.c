/* The C example's taylor2 (examples/plugin-c, compiled in with its entry renamed) with one
 * malloc and free in every step(): sound geometry, a real-time fault. The suite must report its
 * allocations as their own figure and pass it on the geometry (Cli.StressCountsAPluginsMallocs
 * ApartFromItsGeometry). */
#include <stdlib.h>

#include "nurbs_interp/plugin.h"

const nurbs_plugin_api* c_taylor2_entry(const char* name);

static const nurbs_plugin_api* g_taylor2;

static int allocating_step(nurbs_plugin_instance* self, nurbs_plugin_period* out) {
  char* volatile block = malloc(64);
  free(block);
  return g_taylor2->step(self, out);
}

static nurbs_plugin_instance* create(const nurbs_plugin_curve* curve, const nurbs_plugin_settings* settings,
                                     char* error, size_t error_size) {
  return g_taylor2->create(curve, settings, error, error_size);
}
static void reset(nurbs_plugin_instance* self) { g_taylor2->reset(self); }
static void destroy(nurbs_plugin_instance* self) { g_taylor2->destroy(self); }

static const nurbs_plugin_api kApi = {
    NURBS_PLUGIN_ABI_VERSION, "allocating-taylor2", create, allocating_step, reset, destroy};

NURBS_PLUGIN_EXPORT const nurbs_plugin_api* nurbs_plugin_entry(const char* name) {
  if (name) return NULL;
  g_taylor2 = c_taylor2_entry(NULL);
  return g_taylor2 ? &kApi : NULL;
}
