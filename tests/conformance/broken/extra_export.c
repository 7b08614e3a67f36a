/* Broken plugin: exports a function besides saccade_entry (built without the version script).
 * Caught by library.exports. */
#include "base.h"
SACCADE_EXPORT int broken_helper_exported(int x);
SACCADE_EXPORT int broken_helper_exported(int x) { return x + base_refs; }
