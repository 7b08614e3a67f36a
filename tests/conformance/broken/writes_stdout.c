/* Broken plugin: prints to stdout in process. Caught by the stdout watch of every check that
 * calls process. */
#include <stdio.h>
#include <saccade/saccade.h>
static saccade_status_t chatty_process(const saccade_node_t *self, const saccade_process_args_t *args);
#define BROKEN_PROCESS chatty_process
#include "base.h"
static saccade_status_t chatty_process(const saccade_node_t *self, const saccade_process_args_t *args) {
  printf("processing a frame\n"); /* defect: stdout belongs to the host */
  fflush(stdout);
  return base_process(self, args);
}
