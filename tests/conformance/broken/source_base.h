/* A small, correct source written directly against saccade.h: emits a 16x12 GRAY32F ramp that
 * moves by one pixel per frame, then SACCADE_END_OF_STREAM after `frames` frames. Included by
 * good/source.c as is, and by broken plugins that plant one defect through the SOURCE_* hooks.
 *   output map (saccade.image, GRAY32F)   param frames (int, [1, 1000], default 100) */
#ifndef SACCADE_SOURCE_BASE_H
#define SACCADE_SOURCE_BASE_H

#include <saccade/saccade.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef SOURCE_NODE_ID
#define SOURCE_NODE_ID "org.saccade_tests.source"
#endif
#ifndef SOURCE_PIXEL
#define SOURCE_PIXEL(x, y, frame) ((float)((x) + (y) + (frame)) / 64.0f)
#endif

typedef struct source_state {
  const saccade_host_t *host;
  int64_t frames;
  int64_t frame;
  saccade_node_t node;
} source_state_t;

static source_state_t *source_of(const saccade_node_t *self) {
  return (source_state_t *)self->node_data;
}

static saccade_status_t source_process(const saccade_node_t *self,
                                       const saccade_process_args_t *args) {
  source_state_t *s = source_of(self);
  saccade_packet_t *out;
  saccade_image_t *im;
  uint32_t x, y;
  if (s->frame >= s->frames) return SACCADE_END_OF_STREAM;
  out = s->host->alloc_image(s->host, 0, 16, 12, SACCADE_PIXEL_GRAY32F);
  if (!out) return SACCADE_ERROR_OUT_OF_MEMORY; /* the host has set the error */
  im = (saccade_image_t *)out->payload;
  for (y = 0; y < im->height; ++y) {
    float *row = (float *)(im->data + (size_t)y * im->stride);
    for (x = 0; x < im->width; ++x) row[x] = SOURCE_PIXEL(x, y, s->frame);
  }
  out->timestamp_ns = s->frame * 33333333;
  ++s->frame;
  args->outputs[0] = out;
  return SACCADE_OK;
}

static saccade_status_t source_ok(const saccade_node_t *self) {
  (void)self;
  return SACCADE_OK;
}
static saccade_status_t source_reset(const saccade_node_t *self) {
  source_of(self)->frame = 0;
  return SACCADE_OK;
}
static void source_destroy(const saccade_node_t *self) { free(source_of(self)); }
static const void *source_node_extension(const saccade_node_t *self, const char *id) {
  (void)self;
  (void)id;
  return NULL;
}

static const int32_t source_gray32f[] = {SACCADE_PIXEL_GRAY32F};
static const saccade_port_desc_t source_out = {sizeof(saccade_port_desc_t), "map",
                                               SACCADE_PORT_OUTPUT, SACCADE_TYPE_IMAGE,
                                               source_gray32f, 1, 0, "A moving ramp"};
static const saccade_port_desc_t *const source_ports[] = {&source_out};
static const saccade_param_desc_t source_frames = {
    sizeof(saccade_param_desc_t), "frames", SACCADE_PARAM_INT,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX, {SACCADE_PARAM_INT, false, 100, 0, NULL, NULL, 0},
    1, 1000, 1, "", NULL, 0, 0, 0, "Frames before the end of the stream"};
static const saccade_param_desc_t *const source_params[] = {&source_frames};
static const char *const source_tags[] = {"test"};
static const saccade_node_descriptor_t source_descriptor = {
    sizeof(saccade_node_descriptor_t), SOURCE_NODE_ID, "Test source", "1.0.0",
    "Emits a moving GRAY32F ramp", "Saccade tests", "Apache-2.0", SACCADE_KIND_SOURCE,
    source_tags, 1, NULL, SACCADE_NODE_DETERMINISTIC, source_ports, 1, source_params, 1};

static uint32_t source_count(const saccade_node_factory_t *f) {
  (void)f;
  return 1;
}
static const saccade_node_descriptor_t *source_descriptor_at(const saccade_node_factory_t *f,
                                                             uint32_t index) {
  (void)f;
  return index == 0 ? &source_descriptor : NULL;
}
static const saccade_node_t *source_create(const saccade_node_factory_t *f, const char *id,
                                           const saccade_host_t *host,
                                           const saccade_value_t *params, uint32_t param_count) {
  source_state_t *s;
  (void)f;
  if (strcmp(id, SOURCE_NODE_ID) != 0 || param_count != 1) {
    host->set_error(host, "unknown node id or wrong param count");
    return NULL;
  }
  s = (source_state_t *)calloc(1, sizeof *s);
  if (!s) {
    host->set_error(host, "out of memory");
    return NULL;
  }
  s->host = host;
  s->frames = params[0].i;
  s->node.struct_size = sizeof(saccade_node_t);
  s->node.node_data = s;
  s->node.start = source_ok;
  s->node.process = source_process;
  s->node.stop = source_ok;
  s->node.reset = source_reset;
  s->node.destroy = source_destroy;
  s->node.get_extension = source_node_extension;
  return &s->node;
}
static const saccade_node_factory_t source_factory = {sizeof(saccade_node_factory_t), source_count,
                                                      source_descriptor_at, source_create};
static bool source_init(const char *path) {
  (void)path;
  return true;
}
static void source_deinit(void) {}
static const void *source_get_factory(const char *id) {
  return strcmp(id, SACCADE_NODE_FACTORY_ID) == 0 ? &source_factory : NULL;
}
SACCADE_EXPORT const saccade_entry_t saccade_entry = {
    sizeof(saccade_entry_t), SACCADE_ABI_VERSION_INIT, "saccade-test-source", "1.0.0",
    source_init, source_deinit, source_get_factory};

#endif
