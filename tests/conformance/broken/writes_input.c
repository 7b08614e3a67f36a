/* Broken plugin: writes into its input image (zeroes the first row) before inverting. Caught by
 * dataflow.inputs_unmodified. */
#include <saccade/saccade.h>
static saccade_status_t scribble_process(const saccade_node_t *self, const saccade_process_args_t *args);
#define BROKEN_PROCESS scribble_process
#include "base.h"
static saccade_status_t scribble_process(const saccade_node_t *self, const saccade_process_args_t *args) {
  saccade_status_t status;
  const saccade_image_t *im = base_input(self, args, &status);
  if (!im) return status;
  memset(im->data, 0, im->width); /* inputs are read-only: this is the defect */
  return base_invert(self, args, im);
}
