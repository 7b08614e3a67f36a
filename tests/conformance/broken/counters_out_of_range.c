/* Broken plugin: saccade.ext.counters/1 counts 2 counters but get(2) still answers true.
 * Caught by extensions.counters. */
#define BROKEN_COUNTER_NAMES "frames", "bad_crc"
#define BROKEN_COUNTER_LIMIT 3
#include "base.h"
