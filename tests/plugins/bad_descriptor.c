/* Test library whose one node has several descriptor errors at once: a SemVer that is not one,
 * an uppercase port name, a default outside its range and an enum default index out of range.
 * The host must refuse the library and list every problem. */
#include <saccade/saccade.h>

#include <string.h>

static const saccade_port_desc_t in_port = {
    sizeof(saccade_port_desc_t), "Image", SACCADE_PORT_INPUT, SACCADE_TYPE_IMAGE, NULL, 0, 0, ""};
static const saccade_port_desc_t out_port = {
    sizeof(saccade_port_desc_t), "out", SACCADE_PORT_OUTPUT, SACCADE_TYPE_IMAGE, NULL, 0, 0, ""};
static const saccade_port_desc_t *const ports[] = {&in_port, &out_port};

static const saccade_param_desc_t p_alpha = {
    sizeof(saccade_param_desc_t), "alpha", SACCADE_PARAM_FLOAT,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX, {SACCADE_PARAM_FLOAT, false, 0, 1.5, NULL, NULL, 0},
    0.0, 1.0, 0.0, NULL, NULL, 0, 0, 0, "Blend factor."};
static const char *const labels[] = {"a", "b"};
static const saccade_param_desc_t p_mode = {
    sizeof(saccade_param_desc_t), "mode", SACCADE_PARAM_ENUM, 0,
    {SACCADE_PARAM_ENUM, false, 2, 0.0, NULL, NULL, 0}, 0.0, 0.0, 0.0, NULL, labels, 2, 0, 0, ""};
static const saccade_param_desc_t *const params[] = {&p_alpha, &p_mode};

static const saccade_node_descriptor_t node = {
    sizeof(saccade_node_descriptor_t), "test.bad_descriptor.node", "Bad node", "1.0", "Broken.",
    "Saccade tests", "Apache-2.0", SACCADE_KIND_FILTER, NULL, 0, NULL, 0, ports, 2, params, 2};

static uint32_t count(const saccade_node_factory_t *factory) {
  (void)factory;
  return 1;
}

static const saccade_node_descriptor_t *descriptor(const saccade_node_factory_t *factory,
                                                   uint32_t index) {
  (void)factory;
  return index == 0 ? &node : NULL;
}

static const saccade_node_t *create(const saccade_node_factory_t *factory, const char *id,
                                    const saccade_host_t *host, const saccade_value_t *values,
                                    uint32_t value_count) {
  (void)factory;
  (void)id;
  (void)values;
  (void)value_count;
  host->set_error(host, "this test node cannot be instantiated");
  return NULL;
}

static const saccade_node_factory_t factory = {sizeof(saccade_node_factory_t), count, descriptor,
                                               create};

static bool init(const char *path) {
  (void)path;
  return true;
}

static void deinit(void) {}

static const void *get_factory(const char *id) {
  return strcmp(id, SACCADE_NODE_FACTORY_ID) == 0 ? &factory : NULL;
}

SACCADE_EXPORT const saccade_entry_t saccade_entry = {
    sizeof(saccade_entry_t), SACCADE_ABI_VERSION_INIT, "saccade-test-bad", "0.1.0", init, deinit,
    get_factory};
