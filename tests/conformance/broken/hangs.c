/* Broken plugin: process never returns. Caught as `timeout`. */
#include <unistd.h>
#include <saccade/saccade.h>
static saccade_status_t hanging_process(const saccade_node_t *self, const saccade_process_args_t *args);
#define BROKEN_PROCESS hanging_process
#include "base.h"
static saccade_status_t hanging_process(const saccade_node_t *self, const saccade_process_args_t *args) {
  (void)self;
  (void)args;
  for (;;) sleep(1);
  return SACCADE_OK;
}
