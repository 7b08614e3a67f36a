/* Broken plugin: allocates a scratch buffer with malloc on every frame (and frees it).
 * Caught by dataflow.steady_state_allocation (heap calls from the plugin). */
#include <saccade/saccade.h>
static saccade_status_t mallocing_process(const saccade_node_t *self, const saccade_process_args_t *args);
#define BROKEN_PROCESS mallocing_process
#include "base.h"
static saccade_status_t mallocing_process(const saccade_node_t *self, const saccade_process_args_t *args) {
  saccade_status_t status;
  const saccade_image_t *im = base_input(self, args, &status);
  volatile uint8_t *scratch;
  if (!im) return status;
  scratch = (volatile uint8_t *)malloc((size_t)im->width * im->height); /* defect */
  if (!scratch) return base_fail(self, SACCADE_ERROR_OUT_OF_MEMORY, "out of memory");
  scratch[0] = im->data[0];
  status = base_invert(self, args, im);
  free((void *)scratch);
  return status;
}
