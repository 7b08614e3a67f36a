/* A one- or two-node plugin library for the loader tests. Each test library is a .c file that
 * sets some of these macros and includes this file:
 *   TEST_NODE_ID         id of the first node (required)
 *   TEST_SECOND_NODE_ID  if defined, a second node with this id
 *   TEST_ABI_MAJOR/MINOR ABI version the library claims to be built for
 *   TEST_INIT_RESULT     what init returns
 *   TEST_NO_FACTORY      if defined, get_factory returns NULL
 * The nodes cannot be instantiated: the loader only reads descriptors. */
#include <saccade/saccade.h>

#include <string.h>

#ifndef TEST_ABI_MAJOR
#define TEST_ABI_MAJOR SACCADE_ABI_MAJOR
#endif
#ifndef TEST_ABI_MINOR
#define TEST_ABI_MINOR SACCADE_ABI_MINOR
#endif
#ifndef TEST_INIT_RESULT
#define TEST_INIT_RESULT true
#endif

static const saccade_port_desc_t in_port = {
    sizeof(saccade_port_desc_t), "in", SACCADE_PORT_INPUT, SACCADE_TYPE_VECTOR, NULL, 0, 0,
    "Any vector."};
static const saccade_port_desc_t out_port = {
    sizeof(saccade_port_desc_t), "out", SACCADE_PORT_OUTPUT, SACCADE_TYPE_VECTOR, NULL, 0, 0,
    "The same vector."};
static const saccade_port_desc_t *const ports[] = {&in_port, &out_port};

#define TEST_DESCRIPTOR(ID)                                                                   \
  {sizeof(saccade_node_descriptor_t), ID, "Minimal test node", "1.0.0", "Does nothing.",      \
   "Saccade tests", "Apache-2.0", SACCADE_KIND_FILTER, NULL, 0, NULL, 0, ports, 2, NULL, 0}

static const saccade_node_descriptor_t first = TEST_DESCRIPTOR(TEST_NODE_ID);
#ifdef TEST_SECOND_NODE_ID
static const saccade_node_descriptor_t second = TEST_DESCRIPTOR(TEST_SECOND_NODE_ID);
#define TEST_NODE_COUNT 2
#else
#define TEST_NODE_COUNT 1
#endif

static uint32_t count(const saccade_node_factory_t *factory) {
  (void)factory;
  return TEST_NODE_COUNT;
}

static const saccade_node_descriptor_t *descriptor(const saccade_node_factory_t *factory,
                                                   uint32_t index) {
  (void)factory;
  if (index == 0) return &first;
#ifdef TEST_SECOND_NODE_ID
  if (index == 1) return &second;
#endif
  return NULL;
}

static const saccade_node_t *create(const saccade_node_factory_t *factory, const char *id,
                                    const saccade_host_t *host, const saccade_value_t *params,
                                    uint32_t param_count) {
  (void)factory;
  (void)id;
  (void)params;
  (void)param_count;
  host->set_error(host, "this test node cannot be instantiated");
  return NULL;
}

static const saccade_node_factory_t factory = {sizeof(saccade_node_factory_t), count, descriptor,
                                               create};

static bool init(const char *path) {
  (void)path;
  return TEST_INIT_RESULT;
}

static void deinit(void) {}

static const void *get_factory(const char *id) {
#ifdef TEST_NO_FACTORY
  (void)id;
  return NULL;
#else
  return strcmp(id, SACCADE_NODE_FACTORY_ID) == 0 ? &factory : NULL;
#endif
}

SACCADE_EXPORT const saccade_entry_t saccade_entry = {
    sizeof(saccade_entry_t), {TEST_ABI_MAJOR, TEST_ABI_MINOR, 0}, "saccade-test", "0.1.0",
    init, deinit, get_factory};
