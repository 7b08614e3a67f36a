/* A known-good plugin that cannot be created with its default params: create refuses a gain
 * below 1.5 with a message, as a node refuses to be created without its model or rule base.
 * Without values the instance checks are skipped; with `--param gain=1.5` they must pass. */
#include <saccade/saccade.h>

#define BROKEN_NODE_ID "org.saccade_tests.good_needs_param"
#define BROKEN_CREATE needs_param_create
static const saccade_node_t *needs_param_create(const saccade_node_factory_t *f, const char *id,
                                                const saccade_host_t *host,
                                                const saccade_value_t *params,
                                                uint32_t param_count);
#include "../broken/base.h"

static const saccade_node_t *needs_param_create(const saccade_node_factory_t *f, const char *id,
                                                const saccade_host_t *host,
                                                const saccade_value_t *params,
                                                uint32_t param_count) {
  if (param_count == 1 && params[0].f < 1.5) {
    host->set_error(host, "param 'gain' must be at least 1.5 for this test node");
    return NULL;
  }
  return base_create(f, id, host, params, param_count);
}
