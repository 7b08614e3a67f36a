/* Broken plugin: retains every input packet and never releases it (not even in destroy).
 * Caught by dataflow.steady_state_allocation (live packets grow). */
#include <saccade/saccade.h>
static saccade_status_t hoarding_process(const saccade_node_t *self, const saccade_process_args_t *args);
#define BROKEN_PROCESS hoarding_process
#include "base.h"
static saccade_status_t hoarding_process(const saccade_node_t *self, const saccade_process_args_t *args) {
  saccade_status_t status;
  const saccade_image_t *im = base_input(self, args, &status);
  if (!im) return status;
  base_of(self)->host->retain(base_of(self)->host, args->inputs[0].packets[0]); /* defect */
  return base_invert(self, args, im);
}
