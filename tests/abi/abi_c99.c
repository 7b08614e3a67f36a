/* saccade.h compiled as strict C99 (-std=c99 -Wall -Wextra -pedantic -Werror): every struct is
 * statically initialised, read through SACCADE_HAS_FIELD and called through, and the layout as
 * this C compiler sees it is exported for comparison with C++ (abi_layout_test.cpp). C99 has no
 * _Static_assert, so compile-time checks use the negative-array-size trick. */
#include "abi_layout.h"

#include <string.h>

/* Compile-time check: an array of size -1 is an error. */
#define ABI_C_CHECK(name, cond) typedef char abi_c_check_##name[(cond) ? 1 : -1]

/* Every growable struct starts with struct_size, so any version's reader finds it at 0. */
ABI_C_CHECK(image_size_first, offsetof(saccade_image_t, struct_size) == 0);
ABI_C_CHECK(packet_size_first, offsetof(saccade_packet_t, struct_size) == 0);
ABI_C_CHECK(host_size_first, offsetof(saccade_host_t, struct_size) == 0);
ABI_C_CHECK(entry_size_first, offsetof(saccade_entry_t, struct_size) == 0);
ABI_C_CHECK(status_is_int32, sizeof(saccade_status_t) == 4);
ABI_C_CHECK(inline_name_size, sizeof(((saccade_attribute_t *)0)->name) == SACCADE_NAME_SIZE);

static const saccade_abi_fact_t facts[] = {SACCADE_ABI_FACTS};

uint32_t saccade_abi_facts_c(const saccade_abi_fact_t **out) {
  *out = facts;
  return (uint32_t)(sizeof facts / sizeof facts[0]);
}

/* A minimal fake host and a minimal node, wired through every function-pointer type, to prove
 * that the declarations are usable from C, not merely parseable. */
static char last_error[128];

static void host_log(const saccade_host_t *h, int32_t level, const char *m) {
  (void)h; (void)level; (void)m;
}
static void host_set_error(const saccade_host_t *h, const char *m) {
  (void)h;
  strncpy(last_error, m, sizeof last_error - 1);
}
static saccade_packet_t *host_alloc_image(const saccade_host_t *h, uint32_t p, uint32_t w,
                                          uint32_t ht, int32_t f) {
  (void)p; (void)w; (void)ht; (void)f;
  h->set_error(h, "no pools in this test");
  return NULL;
}
static saccade_packet_t *host_alloc_audio(const saccade_host_t *h, uint32_t p, uint32_t r,
                                          uint32_t c, uint32_t n) {
  (void)h; (void)p; (void)r; (void)c; (void)n;
  return NULL;
}
static saccade_packet_t *host_alloc_points(const saccade_host_t *h, uint32_t p, uint32_t w,
                                           uint32_t ht, uint32_t f) {
  (void)h; (void)p; (void)w; (void)ht; (void)f;
  return NULL;
}
static saccade_packet_t *host_alloc_objects(const saccade_host_t *h, uint32_t p, uint32_t c) {
  (void)h; (void)p; (void)c;
  return NULL;
}
static saccade_packet_t *host_alloc_vector(const saccade_host_t *h, uint32_t p, uint32_t c,
                                           bool names) {
  (void)h; (void)p; (void)c; (void)names;
  return NULL;
}
static saccade_packet_t *host_alloc_sized(const saccade_host_t *h, uint32_t p, uint32_t c) {
  (void)h; (void)p; (void)c;
  return NULL;
}
static void host_ref(const saccade_host_t *h, const saccade_packet_t *p) { (void)h; (void)p; }
static int64_t host_now(const saccade_host_t *h) { (void)h; return 42; }
static saccade_status_t host_resolve(const saccade_host_t *h, const char *p, char *o,
                                     uint32_t n) {
  (void)h;
  if (strlen(p) + 1 > n) return SACCADE_ERROR_INVALID_ARGUMENT;
  memcpy(o, p, strlen(p) + 1);
  return SACCADE_OK;
}
static void host_progress(const saccade_host_t *h, double f, const char *m) {
  (void)h; (void)f; (void)m;
}
static const void *host_ext(const saccade_host_t *h, const char *id) {
  (void)h; (void)id;
  return NULL;
}

static const saccade_host_t fake_host = {
    sizeof(saccade_host_t), SACCADE_ABI_VERSION_INIT, "abi-test", NULL,
    host_log, host_set_error,
    host_alloc_image, host_alloc_audio, host_alloc_points, host_alloc_objects,
    host_alloc_vector, host_alloc_sized, host_alloc_sized,
    host_ref, host_ref, host_now, host_resolve, host_progress, host_ext};

static saccade_status_t node_ok(const saccade_node_t *self) { (void)self; return SACCADE_OK; }
static saccade_status_t node_process(const saccade_node_t *self,
                                     const saccade_process_args_t *args) {
  const saccade_host_t *h = (const saccade_host_t *)self->node_data;
  args->outputs[0] = h->alloc_image(h, 0, 1, 1, SACCADE_PIXEL_GRAY8);
  return args->outputs[0] ? SACCADE_OK : SACCADE_ERROR_OUT_OF_MEMORY;
}
static void node_destroy(const saccade_node_t *self) { (void)self; }
/* saccade.ext.counters/1 from C: one counter, "bad_crc" = 3. */
static uint32_t counters_count(const saccade_node_t *self) { (void)self; return 1; }
static bool counters_get(const saccade_node_t *self, uint32_t index, saccade_counter_t *out) {
  (void)self;
  if (index >= 1 || out == NULL) return false;
  memset(out, 0, sizeof *out);
  out->value = 3;
  strcpy(out->name, "bad_crc");
  strcpy(out->doc, "telegrams dropped for a wrong CRC-16");
  return true;
}
static const saccade_ext_counters_t counters_ext = {sizeof(saccade_ext_counters_t),
                                                    counters_count, counters_get};
static const void *node_ext(const saccade_node_t *self, const char *id) {
  (void)self;
  return strcmp(id, SACCADE_EXT_COUNTERS) == 0 ? (const void *)&counters_ext : NULL;
}

static const int32_t formats[] = {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_DEPTH32F};
static const saccade_port_desc_t port = {sizeof(saccade_port_desc_t), "image",
                                         SACCADE_PORT_INPUT, SACCADE_TYPE_IMAGE, formats, 2,
                                         SACCADE_PORT_OPTIONAL, "doc"};
static const saccade_port_desc_t *const ports[] = {&port};
static const char *const labels[] = {"a", "b"};
static const saccade_param_desc_t param = {
    sizeof(saccade_param_desc_t), "mode", SACCADE_PARAM_ENUM, SACCADE_PARAM_TUNABLE,
    {SACCADE_PARAM_ENUM, false, 1, 0.0, "b", NULL, 0}, 0.0, 0.0, 0.0, NULL, labels, 2, 0, 0,
    "doc"};
static const saccade_param_desc_t *const params[] = {&param};
static const char *const tags[] = {"test"};
static const saccade_node_descriptor_t descriptor = {
    sizeof(saccade_node_descriptor_t), "org.example.abi", "ABI", "1.0.0", "summary", "vendor",
    "Apache-2.0", SACCADE_KIND_SINK, tags, 1, NULL, SACCADE_NODE_DETERMINISTIC, ports, 1,
    params, 1};

static uint32_t factory_count(const saccade_node_factory_t *f) { (void)f; return 1; }
static const saccade_node_descriptor_t *factory_descriptor(const saccade_node_factory_t *f,
                                                           uint32_t i) {
  (void)f;
  return i == 0 ? &descriptor : NULL;
}
static saccade_node_t the_node = {sizeof(saccade_node_t), NULL, node_ok, node_process, node_ok,
                                  node_ok, node_destroy, node_ext};
static const saccade_node_t *factory_create(const saccade_node_factory_t *f, const char *id,
                                            const saccade_host_t *h, const saccade_value_t *v,
                                            uint32_t n) {
  (void)f; (void)v; (void)n;
  if (strcmp(id, descriptor.id) != 0) return NULL;
  the_node.node_data = (void *)h;
  return &the_node;
}
static const saccade_node_factory_t factory = {sizeof(saccade_node_factory_t), factory_count,
                                               factory_descriptor, factory_create};
static bool entry_init(const char *path) { (void)path; return true; }
static void entry_deinit(void) {}
static const void *entry_factory(const char *id) {
  return strcmp(id, SACCADE_NODE_FACTORY_ID) == 0 ? &factory : NULL;
}
/* Not named saccade_entry: this is a test executable, not a plugin. */
static const saccade_entry_t entry = {sizeof(saccade_entry_t), SACCADE_ABI_VERSION_INIT,
                                      "abi-test", "1.0.0", entry_init, entry_deinit,
                                      entry_factory};

int saccade_abi_c_use(void) {
  int passed = 0;
  char resolved[8];
  saccade_intrinsics_t k = {500.0, 500.0, 320.0, 240.0};
  uint8_t pixel = 7;
  saccade_image_t image = {sizeof(saccade_image_t), 1, 1, 1, SACCADE_PIXEL_GRAY8, &pixel, 1,
                           {0.0, 0.0, 0.0, 0.0}};
  float sample = 0.5f;
  saccade_audio_t audio = {sizeof(saccade_audio_t), 16000, 1, 1, &sample};
  saccade_points_t points = {sizeof(saccade_points_t), 0, 0, 1, SACCADE_POINT_RING, 16, 0, 0, 12,
                             NULL};
  saccade_object_t object;
  saccade_objects_t objects = {sizeof(saccade_objects_t), 1, 1, sizeof(saccade_object_t), NULL};
  char names[SACCADE_NAME_SIZE] = "pan";
  saccade_vector_t vector = {sizeof(saccade_vector_t), 1, &sample, names};
  char text_data[] = "kitchen";
  saccade_text_t text = {sizeof(saccade_text_t), 7, 8, text_data};
  saccade_blob_t blob = {sizeof(saccade_blob_t), 1, &pixel};
  saccade_packet_t packet;
  const saccade_packet_t *packet_list[1];
  saccade_input_t input;
  saccade_packet_t *outputs[1] = {NULL};
  saccade_process_args_t args;
  const saccade_node_factory_t *fac;
  const saccade_node_t *node;
  const saccade_ext_counters_t *counters;
  saccade_counter_t counter;
  saccade_value_t value = {SACCADE_PARAM_ENUM, false, 1, 0.0, "b", NULL, 0};

  image.intrinsics = k;
  memset(&object, 0, sizeof object);
  object.id = -1;
  object.flags = SACCADE_OBJECT_HAS_BOX;
  object.attribute_count = 1;
  strcpy(object.attributes[0].name, "attention");
  object.attributes[0].value = 0.25f;
  objects.items = &object;

  memset(&packet, 0, sizeof packet);
  packet.struct_size = sizeof packet;
  packet.type = SACCADE_TYPE_IMAGE;
  packet.payload = &image;
  packet_list[0] = &packet;
  input.count = 1;
  input.packets = packet_list;

  /* 1-6: a reader of the current version sees every field of current-size payloads. */
  passed += SACCADE_HAS_FIELD(&image, saccade_image_t, intrinsics);
  passed += SACCADE_HAS_FIELD(&audio, saccade_audio_t, data);
  passed += SACCADE_HAS_FIELD(&points, saccade_points_t, data);
  passed += SACCADE_HAS_FIELD(&objects, saccade_objects_t, items) &&
            objects.items[0].attributes[0].value == 0.25f;
  passed += SACCADE_HAS_FIELD(&vector, saccade_vector_t, names) &&
            SACCADE_HAS_FIELD(&text, saccade_text_t, data) &&
            SACCADE_HAS_FIELD(&blob, saccade_blob_t, data);
  /* ...and an older, shorter struct hides the fields it did not have. */
  image.struct_size = (uint32_t)offsetof(saccade_image_t, has_intrinsics);
  passed += !SACCADE_HAS_FIELD(&image, saccade_image_t, has_intrinsics) &&
            SACCADE_HAS_FIELD(&image, saccade_image_t, data);

  /* 7-12: the whole call chain, entry -> factory -> descriptor -> node -> host. */
  fac = (const saccade_node_factory_t *)entry.get_factory(SACCADE_NODE_FACTORY_ID);
  passed += entry.init("abi") && fac != NULL && entry.get_factory("nope") == NULL;
  passed += fac->count(fac) == 1 && fac->descriptor(fac, 0)->params[0]->enum_count == 2 &&
            fac->descriptor(fac, 1) == NULL;
  node = fac->create(fac, "org.example.abi", &fake_host, &value, 1);
  passed += node != NULL && node->start(node) == SACCADE_OK;
  args.struct_size = sizeof args;
  args.inputs = &input;
  args.input_count = 1;
  args.outputs = outputs;
  args.output_count = 1;
  args.timestamp_ns = 0;
  passed += node->process(node, &args) == SACCADE_ERROR_OUT_OF_MEMORY &&
            strcmp(last_error, "no pools in this test") == 0;
  passed += node->get_extension(node, "saccade.ext.state/1") == NULL &&
            fake_host.now_ns(&fake_host) == 42 &&
            fake_host.get_extension(&fake_host, "x") == NULL;
  passed += fake_host.resolve_path(&fake_host, "a/b", resolved, sizeof resolved) == SACCADE_OK &&
            fake_host.resolve_path(&fake_host, "too/long/path", resolved, sizeof resolved) ==
                SACCADE_ERROR_INVALID_ARGUMENT;
  /* 13: the counters extension (ABI 1.3) through get_extension. */
  counters = (const saccade_ext_counters_t *)node->get_extension(node, SACCADE_EXT_COUNTERS);
  passed += counters != NULL && SACCADE_HAS_FIELD(counters, saccade_ext_counters_t, get) &&
            counters->count(node) == 1 && counters->get(node, 0, &counter) &&
            counter.value == 3 && strcmp(counter.name, "bad_crc") == 0 &&
            !counters->get(node, 1, &counter);
  node->stop(node);
  node->reset(node);
  node->destroy(node);
  entry.deinit();
  fake_host.log(&fake_host, SACCADE_LOG_INFO, "done");
  fake_host.progress(&fake_host, -1.0, "done");
  fake_host.retain(&fake_host, &packet);
  fake_host.release(&fake_host, &packet);
  return passed;
}
