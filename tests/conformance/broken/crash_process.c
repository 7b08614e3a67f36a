/* Broken plugin: dereferences NULL in process (SIGSEGV). Caught as `crashed` by the dataflow
 * checks. */
#include <stddef.h>
#include <saccade/saccade.h>
static saccade_status_t crash_process(const saccade_node_t *self, const saccade_process_args_t *args);
#define BROKEN_PROCESS crash_process
#include "base.h"
static saccade_status_t crash_process(const saccade_node_t *self, const saccade_process_args_t *args) {
  volatile int *nowhere = NULL;
  (void)self;
  (void)args;
  return (saccade_status_t)*nowhere;
}
