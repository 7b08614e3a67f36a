/* Broken plugin: two counters of saccade.ext.counters/1 share the name "drops".
 * Caught by extensions.counters. */
#define BROKEN_COUNTER_NAMES "frames", "drops", "drops"
#include "base.h"
