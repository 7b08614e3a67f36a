/* A small, correct GRAY8 "invert" filter written directly against saccade.h, shared by the
 * deliberately broken plugins: each includes it after defining the BROKEN_* hooks it needs and
 * plants exactly one defect, so that the validator must single out the right check.
 *   input  image (saccade.image, GRAY8)   output inverted (saccade.image, GRAY8)
 *   param  gain (float, [0, 2], default 1)  */
#ifndef SACCADE_BROKEN_BASE_H
#define SACCADE_BROKEN_BASE_H

#include <saccade/saccade.h>

#include <stdlib.h>
#include <string.h>

#ifndef BROKEN_NODE_ID
#define BROKEN_NODE_ID "org.saccade_tests.broken"
#endif
#ifndef BROKEN_GAIN_DEFAULT
#define BROKEN_GAIN_DEFAULT 1.0
#endif
#ifndef BROKEN_ABI_MAJOR
#define BROKEN_ABI_MAJOR SACCADE_ABI_MAJOR
#endif
#ifndef BROKEN_FLAGS
#define BROKEN_FLAGS SACCADE_NODE_DETERMINISTIC
#endif
#ifndef BROKEN_NODE_COUNT
#define BROKEN_NODE_COUNT 1
#endif
#ifndef BROKEN_API
#define BROKEN_API static
#endif

typedef struct base_state {
  const saccade_host_t *host;
  double gain;
  saccade_node_t node;
} base_state_t;

static base_state_t *base_of(const saccade_node_t *self) { return (base_state_t *)self->node_data; }

/* Fails with a message, as every error must. */
static saccade_status_t base_fail(const saccade_node_t *self, saccade_status_t status,
                                  const char *message) {
  base_of(self)->host->set_error(base_of(self)->host, message);
  return status;
}

/* The input packet, checked; NULL after setting an error. `status` receives the error. */
static const saccade_image_t *base_input(const saccade_node_t *self,
                                         const saccade_process_args_t *args,
                                         saccade_status_t *status) {
  const saccade_packet_t *p;
  const saccade_image_t *im;
  *status = SACCADE_ERROR_BAD_INPUT;
  if (args->input_count < 1 || args->inputs[0].count < 1) {
    base_fail(self, *status, "input 'image': no packet");
    return NULL;
  }
  p = args->inputs[0].packets[args->inputs[0].count - 1];
  if (!p->type || strcmp(p->type, SACCADE_TYPE_IMAGE) != 0) {
    base_fail(self, *status, "input 'image': expected a saccade.image packet");
    return NULL;
  }
  im = (const saccade_image_t *)p->payload;
  if (im->format != SACCADE_PIXEL_GRAY8) {
    base_fail(self, *status, "input 'image': only GRAY8 is accepted");
    return NULL;
  }
  if (im->width == 0 || im->height == 0 || !im->data || im->stride < im->width) {
    base_fail(self, *status, "input 'image': empty or malformed image");
    return NULL;
  }
  *status = SACCADE_OK;
  return im;
}

/* Writes the inverted, scaled image to output 0. */
static saccade_status_t base_invert(const saccade_node_t *self, const saccade_process_args_t *args,
                                    const saccade_image_t *im) {
  base_state_t *s = base_of(self);
  saccade_packet_t *out = s->host->alloc_image(s->host, 0, im->width, im->height,
                                               SACCADE_PIXEL_GRAY8);
  saccade_image_t *o;
  uint32_t x, y;
  if (!out) return SACCADE_ERROR_OUT_OF_MEMORY; /* the host has set the error */
  o = (saccade_image_t *)out->payload;
  for (y = 0; y < im->height; ++y) {
    const uint8_t *src = im->data + (size_t)y * im->stride;
    uint8_t *dst = o->data + (size_t)y * o->stride;
    for (x = 0; x < im->width; ++x) {
      double v = (255.0 - src[x]) * s->gain;
      dst[x] = (uint8_t)(v > 255.0 ? 255.0 : v);
    }
  }
  args->outputs[0] = out;
  return SACCADE_OK;
}

static saccade_status_t base_process(const saccade_node_t *self,
                                     const saccade_process_args_t *args) {
  saccade_status_t status;
  const saccade_image_t *im = base_input(self, args, &status);
  if (!im) return status;
  return base_invert(self, args, im);
}

#ifndef BROKEN_PROCESS
#define BROKEN_PROCESS base_process
#endif

static saccade_status_t base_ok(const saccade_node_t *self) {
  (void)self;
  return SACCADE_OK;
}

#ifndef BROKEN_DESTROY_EXTRA
#define BROKEN_DESTROY_EXTRA(state)
#endif

static void base_destroy(const saccade_node_t *self) {
  base_state_t *s = base_of(self);
  BROKEN_DESTROY_EXTRA(s)
  free(s);
}

/* Optional saccade.ext.counters/1: BROKEN_COUNTER_NAMES lists the names (value k for counter
 * k); BROKEN_COUNTER_LIMIT, if set, is the first index get refuses (default: their number). */
#ifdef BROKEN_COUNTER_NAMES
static const char *const base_counter_names[] = {BROKEN_COUNTER_NAMES};
#define BASE_COUNTER_COUNT (sizeof base_counter_names / sizeof base_counter_names[0])
#ifndef BROKEN_COUNTER_LIMIT
#define BROKEN_COUNTER_LIMIT BASE_COUNTER_COUNT
#endif
static uint32_t base_counter_count(const saccade_node_t *self) {
  (void)self;
  return (uint32_t)BASE_COUNTER_COUNT;
}
static bool base_counter_get(const saccade_node_t *self, uint32_t index, saccade_counter_t *out) {
  (void)self;
  if (index >= BROKEN_COUNTER_LIMIT || !out) return false;
  memset(out, 0, sizeof *out);
  out->value = index;
  strncpy(out->name, base_counter_names[index % BASE_COUNTER_COUNT], sizeof out->name - 1);
  strncpy(out->doc, "a test figure", sizeof out->doc - 1);
  return true;
}
static const saccade_ext_counters_t base_counters = {sizeof(saccade_ext_counters_t),
                                                     base_counter_count, base_counter_get};
#endif

static const void *base_node_extension(const saccade_node_t *self, const char *id) {
  (void)self;
#ifdef BROKEN_COUNTER_NAMES
  if (strcmp(id, SACCADE_EXT_COUNTERS) == 0) return &base_counters;
#else
  (void)id;
#endif
  return NULL;
}

static const int32_t base_gray8[] = {SACCADE_PIXEL_GRAY8};
static const saccade_port_desc_t base_in = {sizeof(saccade_port_desc_t), "image", SACCADE_PORT_INPUT,
                                            SACCADE_TYPE_IMAGE, base_gray8, 1, 0,
                                            "GRAY8 image to invert"};
static const saccade_port_desc_t base_out = {sizeof(saccade_port_desc_t), "inverted",
                                             SACCADE_PORT_OUTPUT, SACCADE_TYPE_IMAGE, base_gray8, 1,
                                             0, "(255 - image) * gain"};
static const saccade_port_desc_t *const base_ports[] = {&base_in, &base_out};
static const saccade_param_desc_t base_gain = {
    sizeof(saccade_param_desc_t),
    "gain",
    SACCADE_PARAM_FLOAT,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX,
    {SACCADE_PARAM_FLOAT, false, 0, BROKEN_GAIN_DEFAULT, NULL, NULL, 0},
    0.0,
    2.0,
    0.1,
    "",
    NULL,
    0,
    0,
    0,
    "Scale applied after inverting"};
static const saccade_param_desc_t *const base_params[] = {&base_gain};
static const char *const base_tags[] = {"test"};

static const saccade_node_descriptor_t base_descriptor = {
    sizeof(saccade_node_descriptor_t), BROKEN_NODE_ID, "Broken test node", "1.0.0",
    "Inverts a GRAY8 image (with one planted defect)", "Saccade tests", "Apache-2.0",
    SACCADE_KIND_FILTER, base_tags, 1, NULL, BROKEN_FLAGS, base_ports, 2, base_params, 1};

static uint32_t base_count(const saccade_node_factory_t *f) {
  (void)f;
  return BROKEN_NODE_COUNT;
}

static const saccade_node_descriptor_t *base_descriptor_at(const saccade_node_factory_t *f,
                                                           uint32_t index) {
  (void)f;
  return index < BROKEN_NODE_COUNT ? &base_descriptor : NULL;
}

static const saccade_node_t *base_create(const saccade_node_factory_t *f, const char *id,
                                         const saccade_host_t *host,
                                         const saccade_value_t *params, uint32_t param_count) {
  base_state_t *s;
  (void)f;
  if (strcmp(id, BROKEN_NODE_ID) != 0 || param_count != 1) {
    host->set_error(host, "unknown node id or wrong param count");
    return NULL;
  }
  s = (base_state_t *)calloc(1, sizeof *s);
  if (!s) {
    host->set_error(host, "out of memory");
    return NULL;
  }
  s->host = host;
  s->gain = params[0].f;
  s->node.struct_size = sizeof(saccade_node_t);
  s->node.node_data = s;
  s->node.start = base_ok;
  s->node.process = BROKEN_PROCESS;
  s->node.stop = base_ok;
  s->node.reset = base_ok;
  s->node.destroy = base_destroy;
  s->node.get_extension = base_node_extension;
  return &s->node;
}

#ifndef BROKEN_CREATE
#define BROKEN_CREATE base_create
#endif
static const saccade_node_factory_t base_factory = {sizeof(saccade_node_factory_t), base_count,
                                                    base_descriptor_at, BROKEN_CREATE};

static int base_refs = 0;
static bool base_init(const char *path) {
  (void)path;
  ++base_refs;
  return true;
}
static void base_deinit(void) { --base_refs; }
static const void *base_get_factory(const char *id) {
  return strcmp(id, SACCADE_NODE_FACTORY_ID) == 0 ? &base_factory : NULL;
}

SACCADE_EXPORT const saccade_entry_t saccade_entry = {
    sizeof(saccade_entry_t), {BROKEN_ABI_MAJOR, SACCADE_ABI_MINOR, SACCADE_ABI_PATCH},
    "saccade-broken-test", "1.0.0", base_init, base_deinit, base_get_factory};

#endif
