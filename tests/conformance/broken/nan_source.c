/* Broken plugin: a source whose GRAY32F map holds NaN at one pixel (only DEPTH32F may).
 * Caught by dataflow.outputs_well_formed. */
#define SOURCE_PIXEL(x, y, frame) ((x) == 3 && (y) == 2 ? NAN : (float)((x) + (y) + (frame)) / 64.0f)
#include "source_base.h"
