/* A known-good plugin with counters: the GRAY8 "invert" filter of ../broken/base.h offering
 * saccade.ext.counters/1 with two well-formed counters; extensions.counters must pass. */
#define BROKEN_NODE_ID "org.saccade_tests.good_counters"
#define BROKEN_COUNTER_NAMES "frames", "bad_crc"
#include "../broken/base.h"
