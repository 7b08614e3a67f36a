/* Broken plugin: flagged deterministic, but its output depends on a counter shared by every
 * instance. Caught by determinism (and threading.concurrent_instances). */
static unsigned shared_calls = 0;
#define SOURCE_PIXEL(x, y, frame) ((float)((x) + (y) + (frame) + (int)(shared_calls++ % 7)) / 64.0f)
#include "source_base.h"
