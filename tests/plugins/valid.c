/* A valid two-node test library (a source and a filter) declaring every kind of port and param
 * the ABI has. The loader and CLI tests compare what the host reports with the values written
 * here. If SACCADE_TEST_INIT_LOG names a file, init and deinit append a line to it, so tests
 * can check that they are paired. */
#include <saccade/saccade.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- test.valid.source: one GRAY8/GRAY16 image output, one param ---- */
static const int32_t source_formats[] = {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16};
static const saccade_port_desc_t source_image = {
    sizeof(saccade_port_desc_t), "image", SACCADE_PORT_OUTPUT, SACCADE_TYPE_IMAGE,
    source_formats, 2, 0, "Test frames."};
static const saccade_port_desc_t *const source_ports[] = {&source_image};

static const saccade_param_desc_t source_fps = {
    sizeof(saccade_param_desc_t), "fps", SACCADE_PARAM_FLOAT,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX, {SACCADE_PARAM_FLOAT, false, 0, 30.0, NULL, NULL, 0},
    1.0, 120.0, 1.0, "Hz", NULL, 0, 0, 0, "Frame rate."};
static const saccade_param_desc_t *const source_params[] = {&source_fps};

static const char *const source_tags[] = {"test", "source"};
static const saccade_node_descriptor_t source = {
    sizeof(saccade_node_descriptor_t), "test.valid.source", "Test source", "1.2.3",
    "Produces test frames.", "Saccade tests", "Apache-2.0", SACCADE_KIND_SOURCE, source_tags, 2,
    NULL, SACCADE_NODE_DETERMINISTIC | SACCADE_NODE_REALTIME, source_ports, 1, source_params, 1};

/* ---- test.valid.filter: two inputs (one optional), one output, a param of every type ---- */
static const int32_t filter_in_formats[] = {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_RGB8};
static const int32_t filter_out_formats[] = {SACCADE_PIXEL_GRAY32F};
static const saccade_port_desc_t filter_image = {
    sizeof(saccade_port_desc_t), "image", SACCADE_PORT_INPUT, SACCADE_TYPE_IMAGE,
    filter_in_formats, 2, 0, "The frame to process."};
static const saccade_port_desc_t filter_mask = {
    sizeof(saccade_port_desc_t), "mask", SACCADE_PORT_INPUT, SACCADE_TYPE_IMAGE, NULL, 0,
    SACCADE_PORT_OPTIONAL, "Pixels to ignore."};
static const saccade_port_desc_t filter_map = {
    sizeof(saccade_port_desc_t), "map", SACCADE_PORT_OUTPUT, SACCADE_TYPE_IMAGE,
    filter_out_formats, 1, 0, "The result."};
static const saccade_port_desc_t *const filter_ports[] = {&filter_image, &filter_mask, &filter_map};

static const char *const mode_labels[] = {"minmax", "max"};
static const double default_weights[] = {0.25, 0.75};

static const saccade_param_desc_t p_alpha = {
    sizeof(saccade_param_desc_t), "alpha", SACCADE_PARAM_FLOAT,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX | SACCADE_PARAM_TUNABLE,
    {SACCADE_PARAM_FLOAT, false, 0, 0.8, NULL, NULL, 0}, 0.0, 1.0, 0.05, NULL, NULL, 0, 0, 0,
    "Blend factor."};
static const saccade_param_desc_t p_grayscale = {
    sizeof(saccade_param_desc_t), "grayscale", SACCADE_PARAM_BOOL, 0,
    {SACCADE_PARAM_BOOL, true, 0, 0.0, NULL, NULL, 0}, 0.0, 0.0, 0.0, NULL, NULL, 0, 0, 0,
    "Convert to gray first."};
static const saccade_param_desc_t p_count = {
    sizeof(saccade_param_desc_t), "count", SACCADE_PARAM_INT,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX, {SACCADE_PARAM_INT, false, 3, 0.0, NULL, NULL, 0},
    1.0, 10.0, 1.0, "frames", NULL, 0, 0, 0, "Frames to average."};
static const saccade_param_desc_t p_mode = {
    sizeof(saccade_param_desc_t), "mode", SACCADE_PARAM_ENUM, 0,
    {SACCADE_PARAM_ENUM, false, 1, 0.0, NULL, NULL, 0}, 0.0, 0.0, 0.0, NULL, mode_labels, 2, 0, 0,
    "Normalization."};
static const saccade_param_desc_t p_label = {
    sizeof(saccade_param_desc_t), "label", SACCADE_PARAM_STRING, 0,
    {SACCADE_PARAM_STRING, false, 0, 0.0, "hello", NULL, 0}, 0.0, 0.0, 0.0, NULL, NULL, 0, 0, 0,
    "A label."};
static const saccade_param_desc_t p_model = {
    sizeof(saccade_param_desc_t), "model", SACCADE_PARAM_PATH, SACCADE_PARAM_REQUIRED,
    {SACCADE_PARAM_PATH, false, 0, 0.0, NULL, NULL, 0}, 0.0, 0.0, 0.0, NULL, NULL, 0, 0, 0,
    "Model file."};
static const saccade_param_desc_t p_weights = {
    sizeof(saccade_param_desc_t), "weights", SACCADE_PARAM_FLOAT_LIST,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX,
    {SACCADE_PARAM_FLOAT_LIST, false, 0, 0.0, NULL, default_weights, 2}, 0.0, 1.0, 0.0, NULL, NULL,
    0, 2, 4, "Channel weights."};
static const saccade_param_desc_t *const filter_params[] = {
    &p_alpha, &p_grayscale, &p_count, &p_mode, &p_label, &p_model, &p_weights};

static const char *const filter_tags[] = {"test"};
static const saccade_node_descriptor_t filter = {
    sizeof(saccade_node_descriptor_t), "test.valid.filter", "Test filter", "0.1.0-rc.1+build.5",
    "Blends test frames.", "Saccade tests", "Apache-2.0 OR MIT", SACCADE_KIND_FILTER, filter_tags,
    1, "Doe and Roe (2020), Sec. 3.1", SACCADE_NODE_SERIAL_INSTANCES, filter_ports, 3,
    filter_params, 7};

/* ---- factory and entry ---- */
static uint32_t count(const saccade_node_factory_t *factory) {
  (void)factory;
  return 2;
}

static const saccade_node_descriptor_t *descriptor(const saccade_node_factory_t *factory,
                                                   uint32_t index) {
  (void)factory;
  return index == 0 ? &source : index == 1 ? &filter : NULL;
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

static void log_call(const char *what) {
  const char *path = getenv("SACCADE_TEST_INIT_LOG");
  if (path == NULL || *path == '\0') return;
  FILE *f = fopen(path, "a");
  if (f == NULL) return;
  fprintf(f, "%s\n", what);
  fclose(f);
}

static bool init(const char *path) {
  (void)path;
  log_call("init");
  return true;
}

static void deinit(void) { log_call("deinit"); }

static const void *get_factory(const char *id) {
  return strcmp(id, SACCADE_NODE_FACTORY_ID) == 0 ? &factory : NULL;
}

SACCADE_EXPORT const saccade_entry_t saccade_entry = {
    sizeof(saccade_entry_t), SACCADE_ABI_VERSION_INIT, "saccade-test-valid", "2.0.1", init, deinit,
    get_factory};
