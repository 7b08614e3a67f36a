/* Broken plugin: its factory lists two nodes with the same id. Caught by
 * descriptor.unique_ids. */
#define BROKEN_NODE_COUNT 2
#include "base.h"
