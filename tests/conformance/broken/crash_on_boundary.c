/* Broken plugin: create crashes (NULL dereference) when 'gain' is at its maximum, a legal
 * value. Caught by params.out_of_range, which creates the node with every boundary value. */
#include <stddef.h>
#include <saccade/saccade.h>
static const saccade_node_t *boundary_create(const saccade_node_factory_t *f, const char *id,
                                             const saccade_host_t *host,
                                             const saccade_value_t *params, uint32_t param_count);
#define BROKEN_CREATE boundary_create
#include "base.h"
static const saccade_node_t *boundary_create(const saccade_node_factory_t *f, const char *id,
                                             const saccade_host_t *host,
                                             const saccade_value_t *params, uint32_t param_count) {
  if (param_count == 1 && params[0].f >= 2.0) {
    volatile const saccade_node_t *nowhere = NULL;
    return (const saccade_node_t *)nowhere->node_data; /* defect */
  }
  return base_create(f, id, host, params, param_count);
}
