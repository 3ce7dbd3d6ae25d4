/* A shared library that is no plug-in: it exports no nurbs_plugin_entry (the suite says so, exit 2). */
int nurbs_not_a_plugin(void) { return 0; }
