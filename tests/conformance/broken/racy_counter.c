/* Broken plugin: every instance counts its pixels in one unguarded global. Its outputs do not
 * depend on the count, so only a ThreadSanitizer build sees the race, in
 * threading.concurrent_instances (the ctest validate.tsan_sees_a_race of the tsan preset). */
static unsigned long racy_pixels = 0;
#define SOURCE_NODE_ID "org.saccade_tests.racy_counter"
#define SOURCE_PIXEL(x, y, frame) \
  ((float)((x) + (y) + (frame) + 0 * (int)(racy_pixels++ & 1u)) / 64.0f)
#include "source_base.h"
