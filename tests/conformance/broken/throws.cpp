// Broken plugin: a raw C ABI process function written in C++ that lets an exception escape.
// Caught by the dataflow checks (failed with the exception, or crashed if it terminates).
#include <stdexcept>

#include <saccade/saccade.h>
static saccade_status_t throwing_process(const saccade_node_t* self, const saccade_process_args_t* args);
#define BROKEN_PROCESS throwing_process
#include "base.h"
static saccade_status_t throwing_process(const saccade_node_t* self, const saccade_process_args_t* args) {
  (void)self;
  (void)args;
  throw std::runtime_error("broken plugin: exception thrown through the C ABI");
}
