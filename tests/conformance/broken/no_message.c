/* Broken plugin: refuses a wrong input format with an error status but never calls set_error.
 * Caught by dataflow.bad_input. */
#include <saccade/saccade.h>
static saccade_status_t silent_process(const saccade_node_t *self, const saccade_process_args_t *args);
#define BROKEN_PROCESS silent_process
#include "base.h"
static saccade_status_t silent_process(const saccade_node_t *self, const saccade_process_args_t *args) {
  const saccade_packet_t *p;
  const saccade_image_t *im;
  if (args->input_count < 1 || args->inputs[0].count < 1) return SACCADE_ERROR_BAD_INPUT;
  p = args->inputs[0].packets[0];
  if (!p->type || strcmp(p->type, SACCADE_TYPE_IMAGE) != 0) return SACCADE_ERROR_BAD_INPUT;
  im = (const saccade_image_t *)p->payload;
  if (im->format != SACCADE_PIXEL_GRAY8) return SACCADE_ERROR_BAD_INPUT; /* no message: defect */
  return base_invert(self, args, im);
}
