/* A plug-in whose library ends the process while it is loaded, before any call: exit(0) from a
 * constructor (ENDS_WITH_EXIT) or abort(). The suite must not end with exit 0 and no result: in
 * process that is a one-line failure, under --isolate a refusal naming how loading it ended
 * (Cli.APluginThatEndsTheProcessWhileLoadingIsRefused). */
#include <stdlib.h>

#include "nurbs_interp/plugin.h"

__attribute__((constructor)) static void on_load(void) {
#ifdef ENDS_WITH_EXIT
  exit(0);
#else
  abort();
#endif
}

NURBS_PLUGIN_EXPORT const nurbs_plugin_api* nurbs_plugin_entry(const char* name) {
  (void)name;
  return NULL;
}
