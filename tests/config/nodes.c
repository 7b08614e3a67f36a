/* Descriptor-only test nodes for the config loader tests: a camera source with image and audio
 * outputs, filters with image, audio and vector ports (so edges of every kind, including type
 * and format mismatches, can be written) and a sink with a required path param. None can be
 * instantiated: the loader only reads descriptors. */
#include <saccade/saccade.h>

#include <stddef.h>
#include <string.h>

#define PORT(var, name, dir, type, formats, count, flags) \
  static const saccade_port_desc_t var = {sizeof(saccade_port_desc_t), name, dir, type, \
                                          formats, count, flags, "Test port."}
#define FLOAT_PARAM(var, name, flags, def, lo, hi) \
  static const saccade_param_desc_t var = { \
      sizeof(saccade_param_desc_t), name, SACCADE_PARAM_FLOAT, flags, \
      {SACCADE_PARAM_FLOAT, false, 0, def, NULL, NULL, 0}, lo, hi, 0.0, NULL, NULL, 0, 0, 0, \
      "Test param."}
#define NODE(var, id, kind, ports, nports, params, nparams) \
  static const saccade_node_descriptor_t var = { \
      sizeof(saccade_node_descriptor_t), id, id, "1.0.0", "Config test node.", "Saccade tests", \
      "Apache-2.0", kind, NULL, 0, NULL, SACCADE_NODE_DETERMINISTIC, ports, nports, params, \
      nparams}

enum { IN = SACCADE_PORT_INPUT, OUT = SACCADE_PORT_OUTPUT, OPT = SACCADE_PORT_OPTIONAL };
#define MINMAX (SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX)

/* ---- test.config.camera: color RGB8, depth DEPTH16, audio ---- */
static const int32_t rgb[] = {SACCADE_PIXEL_RGB8};
static const int32_t depth16[] = {SACCADE_PIXEL_DEPTH16};
static const int32_t gray_or_rgb[] = {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_RGB8};
static const int32_t gray32f[] = {SACCADE_PIXEL_GRAY32F};
PORT(camera_color, "color", OUT, SACCADE_TYPE_IMAGE, rgb, 1, 0);
PORT(camera_depth, "depth", OUT, SACCADE_TYPE_IMAGE, depth16, 1, 0);
PORT(camera_audio, "audio", OUT, SACCADE_TYPE_AUDIO, NULL, 0, 0);
static const saccade_port_desc_t *const camera_ports[] = {&camera_color, &camera_depth,
                                                          &camera_audio};
FLOAT_PARAM(camera_fps, "fps", MINMAX, 30.0, 1.0, 120.0);
static const char *const backend_labels[] = {"sim", "file"};
static const saccade_param_desc_t camera_backend = {
    sizeof(saccade_param_desc_t), "backend", SACCADE_PARAM_ENUM, 0,
    {SACCADE_PARAM_ENUM, false, 0, 0.0, NULL, NULL, 0}, 0.0, 0.0, 0.0, NULL, backend_labels, 2,
    0, 0, "Test param."};
static const saccade_param_desc_t camera_scene = {
    sizeof(saccade_param_desc_t), "scene", SACCADE_PARAM_PATH, 0,
    {SACCADE_PARAM_PATH, false, 0, 0.0, "default_scene.yaml", NULL, 0}, 0.0, 0.0, 0.0, NULL,
    NULL, 0, 0, 0, "Test param."};
static const saccade_param_desc_t *const camera_params[] = {&camera_fps, &camera_backend,
                                                            &camera_scene};
NODE(camera, "test.config.camera", SACCADE_KIND_SOURCE, camera_ports, 3, camera_params, 3);

/* ---- test.config.blend: image (GRAY8/RGB8) + optional bias (GRAY32F) -> map (GRAY32F) ---- */
PORT(blend_image, "image", IN, SACCADE_TYPE_IMAGE, gray_or_rgb, 2, 0);
PORT(blend_bias, "bias", IN, SACCADE_TYPE_IMAGE, gray32f, 1, OPT);
PORT(blend_map, "map", OUT, SACCADE_TYPE_IMAGE, gray32f, 1, 0);
static const saccade_port_desc_t *const blend_ports[] = {&blend_image, &blend_bias, &blend_map};
FLOAT_PARAM(blend_alpha, "alpha", MINMAX, 0.8, 0.0, 1.0);
static const saccade_param_desc_t blend_count = {
    sizeof(saccade_param_desc_t), "count", SACCADE_PARAM_INT, MINMAX,
    {SACCADE_PARAM_INT, false, 3, 0.0, NULL, NULL, 0}, 1.0, 10.0, 1.0, NULL, NULL, 0, 0, 0,
    "Test param."};
static const saccade_param_desc_t blend_model = {
    sizeof(saccade_param_desc_t), "model", SACCADE_PARAM_PATH, SACCADE_PARAM_REQUIRED,
    {SACCADE_PARAM_PATH, false, 0, 0.0, NULL, NULL, 0}, 0.0, 0.0, 0.0, NULL, NULL, 0, 0, 0,
    "Test param."};
static const double default_weights[] = {0.5, 0.5};
static const saccade_param_desc_t blend_weights = {
    sizeof(saccade_param_desc_t), "weights", SACCADE_PARAM_FLOAT_LIST, MINMAX,
    {SACCADE_PARAM_FLOAT_LIST, false, 0, 0.0, NULL, default_weights, 2}, 0.0, 1.0, 0.0, NULL,
    NULL, 0, 2, 4, "Test param."};
static const saccade_param_desc_t blend_grayscale = {
    sizeof(saccade_param_desc_t), "grayscale", SACCADE_PARAM_BOOL, 0,
    {SACCADE_PARAM_BOOL, true, 0, 0.0, NULL, NULL, 0}, 0.0, 0.0, 0.0, NULL, NULL, 0, 0, 0,
    "Test param."};
static const saccade_param_desc_t *const blend_params[] = {
    &blend_alpha, &blend_count, &blend_model, &blend_weights, &blend_grayscale};
NODE(blend, "test.config.blend", SACCADE_KIND_FILTER, blend_ports, 3, blend_params, 5);

/* ---- test.config.sound: audio + optional frame -> bias (GRAY32F) ---- */
PORT(sound_audio, "audio", IN, SACCADE_TYPE_AUDIO, NULL, 0, 0);
PORT(sound_frame, "frame", IN, SACCADE_TYPE_IMAGE, NULL, 0, OPT);
PORT(sound_bias, "bias", OUT, SACCADE_TYPE_IMAGE, gray32f, 1, 0);
static const saccade_port_desc_t *const sound_ports[] = {&sound_audio, &sound_frame, &sound_bias};
NODE(sound, "test.config.sound", SACCADE_KIND_FILTER, sound_ports, 3, NULL, 0);

/* ---- test.config.controller: map (GRAY32F) -> command (vector) ---- */
PORT(controller_map, "map", IN, SACCADE_TYPE_IMAGE, gray32f, 1, 0);
PORT(controller_command, "command", OUT, SACCADE_TYPE_VECTOR, NULL, 0, 0);
static const saccade_port_desc_t *const controller_ports[] = {&controller_map,
                                                              &controller_command};
NODE(controller, "test.config.controller", SACCADE_KIND_FILTER, controller_ports, 2, NULL, 0);

/* ---- test.config.ptu: optional command (vector) -> view (RGB8); steered by feedback ---- */
PORT(ptu_command, "command", IN, SACCADE_TYPE_VECTOR, NULL, 0, OPT);
PORT(ptu_view, "view", OUT, SACCADE_TYPE_IMAGE, rgb, 1, 0);
static const saccade_port_desc_t *const ptu_ports[] = {&ptu_command, &ptu_view};
NODE(ptu, "test.config.ptu", SACCADE_KIND_FILTER, ptu_ports, 2, NULL, 0);

/* ---- test.config.pantilt: the same ports, flagged SACCADE_NODE_STEPPED (runs without commands) */
static const saccade_node_descriptor_t pantilt = {
    sizeof(saccade_node_descriptor_t), "test.config.pantilt", "test.config.pantilt", "1.0.0",
    "Config test node.", "Saccade tests", "Apache-2.0", SACCADE_KIND_FILTER, NULL, 0, NULL,
    SACCADE_NODE_DETERMINISTIC | SACCADE_NODE_STEPPED, ptu_ports, 2, NULL, 0};

/* ---- test.config.sink: image (any format) + optional vector; required path ---- */
PORT(sink_image, "image", IN, SACCADE_TYPE_IMAGE, NULL, 0, 0);
PORT(sink_vector, "vector", IN, SACCADE_TYPE_VECTOR, NULL, 0, OPT);
static const saccade_port_desc_t *const sink_ports[] = {&sink_image, &sink_vector};
static const saccade_param_desc_t sink_file = {
    sizeof(saccade_param_desc_t), "file", SACCADE_PARAM_PATH, SACCADE_PARAM_REQUIRED,
    {SACCADE_PARAM_PATH, false, 0, 0.0, NULL, NULL, 0}, 0.0, 0.0, 0.0, NULL, NULL, 0, 0, 0,
    "Test param."};
static const saccade_param_desc_t *const sink_params[] = {&sink_file};
NODE(sink, "test.config.sink", SACCADE_KIND_SINK, sink_ports, 2, sink_params, 1);

static const saccade_node_descriptor_t *const all_nodes[] = {&camera, &blend, &sound,
                                                             &controller, &ptu, &pantilt,
                                                             &sink};
#define NODE_COUNT (sizeof all_nodes / sizeof all_nodes[0])

static uint32_t count(const saccade_node_factory_t *factory) {
  (void)factory;
  return (uint32_t)NODE_COUNT;
}

static const saccade_node_descriptor_t *descriptor(const saccade_node_factory_t *factory,
                                                   uint32_t index) {
  (void)factory;
  return index < NODE_COUNT ? all_nodes[index] : NULL;
}

static const saccade_node_t *create(const saccade_node_factory_t *factory, const char *id,
                                    const saccade_host_t *host, const saccade_value_t *params,
                                    uint32_t param_count) {
  (void)factory;
  (void)id;
  (void)params;
  (void)param_count;
  host->set_error(host, "config test nodes cannot be instantiated");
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
    sizeof(saccade_entry_t), SACCADE_ABI_VERSION_INIT, "saccade-test-config", "1.0.0", init,
    deinit, get_factory};
