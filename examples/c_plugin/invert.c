/* org.example.c.invert — a Saccade node written in plain C99 against saccade.h alone.
 *
 * Inverts the gray range [low, high] of a GRAY8 image: each pixel is first clamped to
 * [low, high], then mirrored inside it, out = low + high - clamp(in, low, high). With the
 * defaults (0, 255) this is the photographic negative, out = 255 - in.
 *
 *   ports:  in  image  saccade.image GRAY8
 *           out inverted saccade.image GRAY8
 *   params: low  int [0, 255] = 0    lower end of the range
 *           high int [0, 255] = 255  upper end of the range (must be >= low)
 *
 *   nodes:
 *     negative:
 *       plugin: org.example.c.invert
 *       inputs: { image: camera.gray }
 *       params: { low: 16, high: 235 }     # later nodes read negative.inverted
 *
 * Read this file top to bottom as a tutorial: it shows everything a library must provide — the
 * static descriptor (ports and params as plain data), the instance lifecycle, error reporting
 * through the host, and the single exported `saccade_entry` that ties it together. A C++ author
 * would use saccade/plugin.hpp instead, which generates all of this from a class.
 */
#include <saccade/saccade.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------------------------------------
 * The descriptor. Everything here is static const data: the host reads it while scanning the
 * plugin path, without creating an instance, so it must not depend on anything run-time.
 * ------------------------------------------------------------------------------------------- */

#define INVERT_ID "org.example.c.invert"

/* The pixel formats the ports accept/produce. The host type-checks every edge against this list
 * before the first frame, so process() only sees another format when a caller bypasses the
 * graph (the validator does exactly that, on purpose). */
static const int32_t gray8_only[] = {SACCADE_PIXEL_GRAY8};

static const saccade_port_desc_t port_in = {
    sizeof(saccade_port_desc_t),                  /* struct_size: lets later minors append */
    "image",                                       /* name */
    SACCADE_PORT_INPUT,                            /* direction */
    SACCADE_TYPE_IMAGE,                            /* type id */
    gray8_only, 1,                                 /* formats, format_count */
    0,                                             /* flags: a required input */
    "The image to invert; any size, rows may be padded."};

static const saccade_port_desc_t port_out = {
    sizeof(saccade_port_desc_t), "inverted", SACCADE_PORT_OUTPUT, SACCADE_TYPE_IMAGE,
    gray8_only, 1, 0, "The inverted image, same size and timestamp as the input."};

/* Inputs and outputs in one list; process() indexes each direction separately, so `image` is
 * input 0 and `inverted` output 0. Names are unique across both directions: a graph refers to
 * an output as `node.port`. */
static const saccade_port_desc_t *const ports[] = {&port_in, &port_out};

/* Parameter indices: the host passes values to create() in descriptor order. */
enum { PARAM_LOW = 0, PARAM_HIGH = 1, PARAM_COUNT = 2 };

static const saccade_param_desc_t param_low = {
    sizeof(saccade_param_desc_t),
    "low",
    SACCADE_PARAM_INT,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX,
    {SACCADE_PARAM_INT, false, 0, 0.0, NULL, NULL, 0}, /* default_value: 0 */
    0.0, 255.0, 1.0,                                   /* min, max, step */
    "gray level",                                      /* unit */
    NULL, 0,                                           /* enum labels: not an enum */
    0, 0,                                              /* list counts: not a list */
    "Lower end of the inverted range; darker pixels are clamped to it first."};

static const saccade_param_desc_t param_high = {
    sizeof(saccade_param_desc_t),
    "high",
    SACCADE_PARAM_INT,
    SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX,
    {SACCADE_PARAM_INT, false, 255, 0.0, NULL, NULL, 0}, /* default_value: 255 */
    0.0, 255.0, 1.0,
    "gray level",
    NULL, 0,
    0, 0,
    "Upper end of the inverted range, at least `low`; brighter pixels are clamped to it first."};

static const saccade_param_desc_t *const params[PARAM_COUNT] = {&param_low, &param_high};

static const char *const tags[] = {"example", "image"};

static const saccade_node_descriptor_t invert_descriptor = {
    sizeof(saccade_node_descriptor_t),
    INVERT_ID,
    "Invert (C example)",
    "1.0.0",
    "Inverts the gray range [low, high] of a GRAY8 image.",
    "Saccade examples",
    "Apache-2.0",
    SACCADE_KIND_FILTER,
    tags, 2,
    NULL, /* paper: this method needs no reference */
    /* Same input, same output, byte for byte; no shared state, so instances may run in
     * parallel (no SERIAL_INSTANCES flag). */
    SACCADE_NODE_DETERMINISTIC,
    ports, 2,
    params, PARAM_COUNT};

/* ---------------------------------------------------------------------------------------------
 * One node instance. The host gives us `host` at create; we keep it to allocate outputs and
 * report errors. The saccade_node_t the host sees is embedded so that `self` leads back here.
 * ------------------------------------------------------------------------------------------- */

typedef struct invert_instance {
  saccade_node_t node; /* first member: a saccade_node_t* is also an invert_instance* */
  const saccade_host_t *host;
  uint8_t lut[256]; /* in -> out for every gray level, computed once at create */
} invert_instance_t;

static invert_instance_t *instance_of(const saccade_node_t *self) {
  return (invert_instance_t *)self->node_data;
}

/* Reports an error message to the host and returns `status`, so that every error path reads
 * `return fail(...)` and none can forget the message the ABI requires. */
static saccade_status_t fail(const saccade_host_t *host, saccade_status_t status,
                             const char *message) {
  host->set_error(host, message);
  return status;
}

/* Stateless between frames, so start, stop and reset have nothing to do; they still exist
 * because the host calls every lifecycle function (none may be NULL). */
static saccade_status_t invert_start(const saccade_node_t *self) {
  (void)self;
  return SACCADE_OK;
}

static saccade_status_t invert_stop(const saccade_node_t *self) {
  (void)self;
  return SACCADE_OK;
}

static saccade_status_t invert_reset(const saccade_node_t *self) {
  (void)self;
  return SACCADE_OK;
}

static const char *format_name(int32_t format) {
  switch (format) {
    case SACCADE_PIXEL_GRAY8: return "GRAY8";
    case SACCADE_PIXEL_GRAY16: return "GRAY16";
    case SACCADE_PIXEL_GRAY32F: return "GRAY32F";
    case SACCADE_PIXEL_RGB8: return "RGB8";
    case SACCADE_PIXEL_BGR8: return "BGR8";
    case SACCADE_PIXEL_DEPTH16: return "DEPTH16";
    case SACCADE_PIXEL_DEPTH32F: return "DEPTH32F";
    default: return "unknown";
  }
}

static saccade_status_t invert_process(const saccade_node_t *self,
                                       const saccade_process_args_t *args) {
  invert_instance_t *inst = instance_of(self);
  const saccade_host_t *host = inst->host;
  const saccade_packet_t *in_packet;
  const saccade_image_t *in;
  saccade_packet_t *out_packet;
  saccade_image_t *out;
  char message[160];
  uint32_t x, y;

  /* Never trust an input: a malformed packet must give an error with a message, not a crash.
   * The host's type check makes these rare in a graph, but a plugin is also run on files and
   * by the validator, which feeds it broken packets on purpose. */
  if (args->input_count < 1 || args->inputs[0].count < 1)
    return fail(host, SACCADE_ERROR_BAD_INPUT, "input 'image': no packet");
  /* Several packets only arrive with the `window` sync policy; the newest is the last. */
  in_packet = args->inputs[0].packets[args->inputs[0].count - 1];
  if (in_packet == NULL || in_packet->payload == NULL || in_packet->type == NULL ||
      strcmp(in_packet->type, SACCADE_TYPE_IMAGE) != 0)
    return fail(host, SACCADE_ERROR_BAD_INPUT, "input 'image': not a saccade.image packet");
  in = (const saccade_image_t *)in_packet->payload;
  /* A payload built against an older minor may be shorter than ours: check before reading. */
  if (!SACCADE_HAS_FIELD(in, saccade_image_t, data))
    return fail(host, SACCADE_ERROR_BAD_INPUT, "input 'image': image struct too small");
  if (in->format != SACCADE_PIXEL_GRAY8) {
    snprintf(message, sizeof message,
             "input 'image': pixel format %s (%d) is not supported; this node accepts GRAY8",
             format_name(in->format), (int)in->format);
    return fail(host, SACCADE_ERROR_BAD_INPUT, message);
  }
  if (in->width == 0 || in->height == 0 || in->data == NULL) {
    snprintf(message, sizeof message, "input 'image': empty image (%ux%u%s)",
             (unsigned)in->width, (unsigned)in->height, in->data == NULL ? ", no data" : "");
    return fail(host, SACCADE_ERROR_BAD_INPUT, message);
  }
  if (in->stride < in->width) {
    snprintf(message, sizeof message, "input 'image': stride %u is smaller than width %u",
             (unsigned)in->stride, (unsigned)in->width);
    return fail(host, SACCADE_ERROR_BAD_INPUT, message);
  }

  /* Outputs come from the host's pools (no malloc per frame). The host has already set the
   * error message when it returns NULL. Timestamp and frame_id are pre-filled from the input. */
  out_packet = host->alloc_image(host, 0, in->width, in->height, SACCADE_PIXEL_GRAY8);
  if (out_packet == NULL) return SACCADE_ERROR_OUT_OF_MEMORY;
  out = (saccade_image_t *)out_packet->payload;

  /* Both images may have padded rows: step by each one's own stride, never by width. */
  for (y = 0; y < in->height; ++y) {
    const uint8_t *src = in->data + (size_t)y * in->stride;
    uint8_t *dst = out->data + (size_t)y * out->stride;
    for (x = 0; x < in->width; ++x) dst[x] = inst->lut[src[x]];
  }
  if (in->has_intrinsics) { /* same pixels, same camera model */
    out->has_intrinsics = 1;
    out->intrinsics = in->intrinsics;
  }

  /* Handing the packet to the host transfers our one reference; we must not release it. */
  args->outputs[0] = out_packet;
  return SACCADE_OK;
}

static void invert_destroy(const saccade_node_t *self) {
  /* Nothing retained, so freeing the instance is all; `self` lives inside it. */
  free(instance_of(self));
}

static const void *invert_get_extension(const saccade_node_t *self, const char *id) {
  (void)self;
  (void)id;
  return NULL; /* no optional extensions: the host then treats the node as plain */
}

/* ---------------------------------------------------------------------------------------------
 * The factory: lists the library's nodes and creates instances. A library with several nodes
 * lists several descriptors here and dispatches on the id in create.
 * ------------------------------------------------------------------------------------------- */

static const saccade_node_descriptor_t *const all_descriptors[] = {&invert_descriptor};
#define NODE_COUNT (sizeof all_descriptors / sizeof all_descriptors[0])

static uint32_t factory_count(const saccade_node_factory_t *factory) {
  (void)factory;
  return (uint32_t)NODE_COUNT;
}

static const saccade_node_descriptor_t *factory_descriptor(const saccade_node_factory_t *factory,
                                                           uint32_t index) {
  (void)factory;
  return index < NODE_COUNT ? all_descriptors[index] : NULL;
}

static const saccade_node_t *factory_create(const saccade_node_factory_t *factory,
                                            const char *id, const saccade_host_t *host,
                                            const saccade_value_t *values, uint32_t value_count) {
  invert_instance_t *inst;
  int64_t low, high, level;
  char message[160];
  (void)factory;

  if (id == NULL || strcmp(id, INVERT_ID) != 0) {
    snprintf(message, sizeof message, "unknown node id '%s'; this library provides " INVERT_ID,
             id ? id : "(null)");
    host->set_error(host, message);
    return NULL;
  }
  /* The host has already checked each value's type and range against the descriptor; what
   * is left to the plugin is the rule across params. */
  if (value_count != PARAM_COUNT) {
    snprintf(message, sizeof message, "expected %d param values, got %u", PARAM_COUNT,
             (unsigned)value_count);
    host->set_error(host, message);
    return NULL;
  }
  low = values[PARAM_LOW].i;
  high = values[PARAM_HIGH].i;
  if (low < 0 || high > 255 || low > high) {
    snprintf(message, sizeof message,
             "param 'low' = %lld must not exceed param 'high' = %lld (both in [0, 255])",
             (long long)low, (long long)high);
    host->set_error(host, message);
    return NULL;
  }

  inst = (invert_instance_t *)calloc(1, sizeof *inst);
  if (inst == NULL) {
    host->set_error(host, "out of memory creating " INVERT_ID);
    return NULL;
  }
  inst->host = host;
  /* A lookup table turns the per-pixel work into one load; 256 entries cover every input. */
  for (level = 0; level < 256; ++level) {
    int64_t clamped = level < low ? low : (level > high ? high : level);
    inst->lut[level] = (uint8_t)(low + high - clamped);
  }

  inst->node.struct_size = sizeof(saccade_node_t);
  inst->node.node_data = inst;
  inst->node.start = invert_start;
  inst->node.process = invert_process;
  inst->node.stop = invert_stop;
  inst->node.reset = invert_reset;
  inst->node.destroy = invert_destroy;
  inst->node.get_extension = invert_get_extension;
  return &inst->node;
}

static const saccade_node_factory_t node_factory = {
    sizeof(saccade_node_factory_t), factory_count, factory_descriptor, factory_create};

/* ---------------------------------------------------------------------------------------------
 * The entry point: the only symbol the library exports (saccade_add_plugin hides the rest).
 * ------------------------------------------------------------------------------------------- */

/* init/deinit are reference-counted because the host (or several hosts in one process) may
 * open the library more than once. Only the [main] thread calls them, so a plain counter is
 * enough. This library has no global state to build, so the count is all there is. */
static unsigned init_count = 0;

static bool entry_init(const char *library_path) {
  (void)library_path; /* a plugin with data files would locate them relative to this */
  ++init_count;
  return true;
}

static void entry_deinit(void) {
  if (init_count > 0) --init_count;
}

static const void *entry_get_factory(const char *factory_id) {
  if (factory_id != NULL && strcmp(factory_id, SACCADE_NODE_FACTORY_ID) == 0)
    return &node_factory;
  return NULL;
}

SACCADE_EXPORT const saccade_entry_t saccade_entry = {
    sizeof(saccade_entry_t),  SACCADE_ABI_VERSION_INIT, "saccade-example-c", "1.0.0",
    entry_init,               entry_deinit,             entry_get_factory};
