/* The layout facts of saccade.h that C and C++ must agree on: sizeof every ABI struct and enum,
 * offsetof every member, and the value of every constant. Included by the C99 and the C++20
 * translation unit, which each compute the list with their own compiler; the test compares. */
#ifndef SACCADE_TESTS_ABI_LAYOUT_H
#define SACCADE_TESTS_ABI_LAYOUT_H

#include <saccade/saccade.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct saccade_abi_fact {
  const char *name; /* "sizeof T", "offsetof T.field" or a constant's name */
  long long value;
} saccade_abi_fact_t;

/* Facts as the C99 compiler sees them. */
uint32_t saccade_abi_facts_c(const saccade_abi_fact_t **facts);
/* Facts as the C++20 compiler sees them. */
uint32_t saccade_abi_facts_cxx(const saccade_abi_fact_t **facts);
/* Exercises every struct from C (static initialisation, SACCADE_HAS_FIELD, calls through the
 * function pointers); returns the number of checks that held, SACCADE_ABI_C_USE_CHECKS if all. */
int saccade_abi_c_use(void);
#define SACCADE_ABI_C_USE_CHECKS 13

#ifdef __cplusplus
}
#endif

#define SACCADE_ABI_SIZE(T) {"sizeof " #T, (long long)sizeof(T)},
#define SACCADE_ABI_FIELD(T, f) \
  {"offsetof " #T "." #f, (long long)offsetof(T, f)}, \
  {"sizeof " #T "." #f, (long long)sizeof(((T *)0)->f)},
#define SACCADE_ABI_CONST(c) {#c, (long long)(c)},

/* Every struct, every member, every constant of saccade.h v1.0. */
#define SACCADE_ABI_FACTS                                                                      \
  SACCADE_ABI_SIZE(saccade_status_t)                                                           \
  SACCADE_ABI_SIZE(saccade_version_t)                                                          \
  SACCADE_ABI_FIELD(saccade_version_t, major)                                                  \
  SACCADE_ABI_FIELD(saccade_version_t, minor)                                                  \
  SACCADE_ABI_FIELD(saccade_version_t, patch)                                                  \
  SACCADE_ABI_SIZE(saccade_pixel_format_t)                                                     \
  SACCADE_ABI_SIZE(saccade_intrinsics_t)                                                       \
  SACCADE_ABI_FIELD(saccade_intrinsics_t, fx)                                                  \
  SACCADE_ABI_FIELD(saccade_intrinsics_t, fy)                                                  \
  SACCADE_ABI_FIELD(saccade_intrinsics_t, cx)                                                  \
  SACCADE_ABI_FIELD(saccade_intrinsics_t, cy)                                                  \
  SACCADE_ABI_SIZE(saccade_image_t)                                                            \
  SACCADE_ABI_FIELD(saccade_image_t, struct_size)                                              \
  SACCADE_ABI_FIELD(saccade_image_t, width)                                                    \
  SACCADE_ABI_FIELD(saccade_image_t, height)                                                   \
  SACCADE_ABI_FIELD(saccade_image_t, stride)                                                   \
  SACCADE_ABI_FIELD(saccade_image_t, format)                                                   \
  SACCADE_ABI_FIELD(saccade_image_t, data)                                                     \
  SACCADE_ABI_FIELD(saccade_image_t, has_intrinsics)                                           \
  SACCADE_ABI_FIELD(saccade_image_t, intrinsics)                                               \
  SACCADE_ABI_SIZE(saccade_audio_t)                                                            \
  SACCADE_ABI_FIELD(saccade_audio_t, struct_size)                                              \
  SACCADE_ABI_FIELD(saccade_audio_t, sample_rate)                                              \
  SACCADE_ABI_FIELD(saccade_audio_t, channels)                                                 \
  SACCADE_ABI_FIELD(saccade_audio_t, frames)                                                   \
  SACCADE_ABI_FIELD(saccade_audio_t, data)                                                     \
  SACCADE_ABI_SIZE(saccade_points_t)                                                           \
  SACCADE_ABI_FIELD(saccade_points_t, struct_size)                                             \
  SACCADE_ABI_FIELD(saccade_points_t, count)                                                   \
  SACCADE_ABI_FIELD(saccade_points_t, width)                                                   \
  SACCADE_ABI_FIELD(saccade_points_t, height)                                                  \
  SACCADE_ABI_FIELD(saccade_points_t, fields)                                                  \
  SACCADE_ABI_FIELD(saccade_points_t, point_stride)                                            \
  SACCADE_ABI_FIELD(saccade_points_t, offset_intensity)                                        \
  SACCADE_ABI_FIELD(saccade_points_t, offset_rgb)                                              \
  SACCADE_ABI_FIELD(saccade_points_t, offset_ring)                                             \
  SACCADE_ABI_FIELD(saccade_points_t, data)                                                    \
  SACCADE_ABI_SIZE(saccade_attribute_t)                                                        \
  SACCADE_ABI_FIELD(saccade_attribute_t, name)                                                 \
  SACCADE_ABI_FIELD(saccade_attribute_t, value)                                                \
  SACCADE_ABI_SIZE(saccade_object_t)                                                           \
  SACCADE_ABI_FIELD(saccade_object_t, id)                                                      \
  SACCADE_ABI_FIELD(saccade_object_t, label)                                                   \
  SACCADE_ABI_FIELD(saccade_object_t, score)                                                   \
  SACCADE_ABI_FIELD(saccade_object_t, flags)                                                   \
  SACCADE_ABI_FIELD(saccade_object_t, box)                                                     \
  SACCADE_ABI_FIELD(saccade_object_t, position)                                                \
  SACCADE_ABI_FIELD(saccade_object_t, attribute_count)                                         \
  SACCADE_ABI_FIELD(saccade_object_t, attributes)                                              \
  SACCADE_ABI_SIZE(saccade_objects_t)                                                          \
  SACCADE_ABI_FIELD(saccade_objects_t, struct_size)                                            \
  SACCADE_ABI_FIELD(saccade_objects_t, count)                                                  \
  SACCADE_ABI_FIELD(saccade_objects_t, capacity)                                               \
  SACCADE_ABI_FIELD(saccade_objects_t, item_size)                                              \
  SACCADE_ABI_FIELD(saccade_objects_t, items)                                                  \
  SACCADE_ABI_SIZE(saccade_vector_t)                                                           \
  SACCADE_ABI_FIELD(saccade_vector_t, struct_size)                                             \
  SACCADE_ABI_FIELD(saccade_vector_t, count)                                                   \
  SACCADE_ABI_FIELD(saccade_vector_t, data)                                                    \
  SACCADE_ABI_FIELD(saccade_vector_t, names)                                                   \
  SACCADE_ABI_SIZE(saccade_text_t)                                                             \
  SACCADE_ABI_FIELD(saccade_text_t, struct_size)                                               \
  SACCADE_ABI_FIELD(saccade_text_t, length)                                                    \
  SACCADE_ABI_FIELD(saccade_text_t, capacity)                                                  \
  SACCADE_ABI_FIELD(saccade_text_t, data)                                                      \
  SACCADE_ABI_SIZE(saccade_blob_t)                                                             \
  SACCADE_ABI_FIELD(saccade_blob_t, struct_size)                                               \
  SACCADE_ABI_FIELD(saccade_blob_t, size)                                                      \
  SACCADE_ABI_FIELD(saccade_blob_t, data)                                                      \
  SACCADE_ABI_SIZE(saccade_packet_t)                                                           \
  SACCADE_ABI_FIELD(saccade_packet_t, struct_size)                                             \
  SACCADE_ABI_FIELD(saccade_packet_t, type)                                                    \
  SACCADE_ABI_FIELD(saccade_packet_t, timestamp_ns)                                            \
  SACCADE_ABI_FIELD(saccade_packet_t, seq)                                                     \
  SACCADE_ABI_FIELD(saccade_packet_t, frame_id)                                                \
  SACCADE_ABI_FIELD(saccade_packet_t, payload)                                                 \
  SACCADE_ABI_FIELD(saccade_packet_t, host_data)                                               \
  SACCADE_ABI_SIZE(saccade_param_type_t)                                                       \
  SACCADE_ABI_SIZE(saccade_value_t)                                                            \
  SACCADE_ABI_FIELD(saccade_value_t, type)                                                     \
  SACCADE_ABI_FIELD(saccade_value_t, b)                                                        \
  SACCADE_ABI_FIELD(saccade_value_t, i)                                                        \
  SACCADE_ABI_FIELD(saccade_value_t, f)                                                        \
  SACCADE_ABI_FIELD(saccade_value_t, s)                                                        \
  SACCADE_ABI_FIELD(saccade_value_t, list)                                                     \
  SACCADE_ABI_FIELD(saccade_value_t, count)                                                    \
  SACCADE_ABI_SIZE(saccade_param_desc_t)                                                       \
  SACCADE_ABI_FIELD(saccade_param_desc_t, struct_size)                                         \
  SACCADE_ABI_FIELD(saccade_param_desc_t, name)                                                \
  SACCADE_ABI_FIELD(saccade_param_desc_t, type)                                                \
  SACCADE_ABI_FIELD(saccade_param_desc_t, flags)                                               \
  SACCADE_ABI_FIELD(saccade_param_desc_t, default_value)                                       \
  SACCADE_ABI_FIELD(saccade_param_desc_t, min)                                                 \
  SACCADE_ABI_FIELD(saccade_param_desc_t, max)                                                 \
  SACCADE_ABI_FIELD(saccade_param_desc_t, step)                                                \
  SACCADE_ABI_FIELD(saccade_param_desc_t, unit)                                                \
  SACCADE_ABI_FIELD(saccade_param_desc_t, enum_labels)                                         \
  SACCADE_ABI_FIELD(saccade_param_desc_t, enum_count)                                          \
  SACCADE_ABI_FIELD(saccade_param_desc_t, list_min_count)                                      \
  SACCADE_ABI_FIELD(saccade_param_desc_t, list_max_count)                                      \
  SACCADE_ABI_FIELD(saccade_param_desc_t, doc)                                                 \
  SACCADE_ABI_SIZE(saccade_port_direction_t)                                                   \
  SACCADE_ABI_SIZE(saccade_port_desc_t)                                                        \
  SACCADE_ABI_FIELD(saccade_port_desc_t, struct_size)                                          \
  SACCADE_ABI_FIELD(saccade_port_desc_t, name)                                                 \
  SACCADE_ABI_FIELD(saccade_port_desc_t, direction)                                            \
  SACCADE_ABI_FIELD(saccade_port_desc_t, type)                                                 \
  SACCADE_ABI_FIELD(saccade_port_desc_t, formats)                                              \
  SACCADE_ABI_FIELD(saccade_port_desc_t, format_count)                                         \
  SACCADE_ABI_FIELD(saccade_port_desc_t, flags)                                                \
  SACCADE_ABI_FIELD(saccade_port_desc_t, doc)                                                  \
  SACCADE_ABI_SIZE(saccade_node_kind_t)                                                        \
  SACCADE_ABI_SIZE(saccade_node_descriptor_t)                                                  \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, struct_size)                                    \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, id)                                             \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, name)                                           \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, version)                                        \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, summary)                                        \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, vendor)                                         \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, license)                                        \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, kind)                                           \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, tags)                                           \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, tag_count)                                      \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, paper)                                          \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, flags)                                          \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, ports)                                          \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, port_count)                                     \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, params)                                         \
  SACCADE_ABI_FIELD(saccade_node_descriptor_t, param_count)                                    \
  SACCADE_ABI_SIZE(saccade_log_level_t)                                                        \
  SACCADE_ABI_SIZE(saccade_host_t)                                                             \
  SACCADE_ABI_FIELD(saccade_host_t, struct_size)                                               \
  SACCADE_ABI_FIELD(saccade_host_t, abi_version)                                               \
  SACCADE_ABI_FIELD(saccade_host_t, host_name)                                                 \
  SACCADE_ABI_FIELD(saccade_host_t, host_data)                                                 \
  SACCADE_ABI_FIELD(saccade_host_t, log)                                                       \
  SACCADE_ABI_FIELD(saccade_host_t, set_error)                                                 \
  SACCADE_ABI_FIELD(saccade_host_t, alloc_image)                                               \
  SACCADE_ABI_FIELD(saccade_host_t, alloc_audio)                                               \
  SACCADE_ABI_FIELD(saccade_host_t, alloc_points)                                              \
  SACCADE_ABI_FIELD(saccade_host_t, alloc_objects)                                             \
  SACCADE_ABI_FIELD(saccade_host_t, alloc_vector)                                              \
  SACCADE_ABI_FIELD(saccade_host_t, alloc_text)                                                \
  SACCADE_ABI_FIELD(saccade_host_t, alloc_blob)                                                \
  SACCADE_ABI_FIELD(saccade_host_t, retain)                                                    \
  SACCADE_ABI_FIELD(saccade_host_t, release)                                                   \
  SACCADE_ABI_FIELD(saccade_host_t, now_ns)                                                    \
  SACCADE_ABI_FIELD(saccade_host_t, resolve_path)                                              \
  SACCADE_ABI_FIELD(saccade_host_t, progress)                                                  \
  SACCADE_ABI_FIELD(saccade_host_t, get_extension)                                             \
  SACCADE_ABI_SIZE(saccade_input_t)                                                            \
  SACCADE_ABI_FIELD(saccade_input_t, count)                                                    \
  SACCADE_ABI_FIELD(saccade_input_t, packets)                                                  \
  SACCADE_ABI_SIZE(saccade_process_args_t)                                                     \
  SACCADE_ABI_FIELD(saccade_process_args_t, struct_size)                                       \
  SACCADE_ABI_FIELD(saccade_process_args_t, inputs)                                            \
  SACCADE_ABI_FIELD(saccade_process_args_t, input_count)                                       \
  SACCADE_ABI_FIELD(saccade_process_args_t, outputs)                                           \
  SACCADE_ABI_FIELD(saccade_process_args_t, output_count)                                      \
  SACCADE_ABI_FIELD(saccade_process_args_t, timestamp_ns)                                      \
  SACCADE_ABI_SIZE(saccade_node_t)                                                             \
  SACCADE_ABI_FIELD(saccade_node_t, struct_size)                                               \
  SACCADE_ABI_FIELD(saccade_node_t, node_data)                                                 \
  SACCADE_ABI_FIELD(saccade_node_t, start)                                                     \
  SACCADE_ABI_FIELD(saccade_node_t, process)                                                   \
  SACCADE_ABI_FIELD(saccade_node_t, stop)                                                      \
  SACCADE_ABI_FIELD(saccade_node_t, reset)                                                     \
  SACCADE_ABI_FIELD(saccade_node_t, destroy)                                                   \
  SACCADE_ABI_FIELD(saccade_node_t, get_extension)                                             \
  SACCADE_ABI_SIZE(saccade_node_factory_t)                                                     \
  SACCADE_ABI_FIELD(saccade_node_factory_t, struct_size)                                       \
  SACCADE_ABI_FIELD(saccade_node_factory_t, count)                                             \
  SACCADE_ABI_FIELD(saccade_node_factory_t, descriptor)                                        \
  SACCADE_ABI_FIELD(saccade_node_factory_t, create)                                            \
  SACCADE_ABI_SIZE(saccade_entry_t)                                                            \
  SACCADE_ABI_FIELD(saccade_entry_t, struct_size)                                              \
  SACCADE_ABI_FIELD(saccade_entry_t, abi_version)                                              \
  SACCADE_ABI_FIELD(saccade_entry_t, library_name)                                             \
  SACCADE_ABI_FIELD(saccade_entry_t, library_version)                                          \
  SACCADE_ABI_FIELD(saccade_entry_t, init)                                                     \
  SACCADE_ABI_FIELD(saccade_entry_t, deinit)                                                   \
  SACCADE_ABI_FIELD(saccade_entry_t, get_factory)                                              \
  SACCADE_ABI_SIZE(saccade_ext_state_t)                                                        \
  SACCADE_ABI_FIELD(saccade_ext_state_t, struct_size)                                          \
  SACCADE_ABI_FIELD(saccade_ext_state_t, model_param)                                          \
  SACCADE_ABI_FIELD(saccade_ext_state_t, save)                                                 \
  SACCADE_ABI_FIELD(saccade_ext_state_t, load)                                                 \
  SACCADE_ABI_SIZE(saccade_ext_train_t)                                                        \
  SACCADE_ABI_FIELD(saccade_ext_train_t, struct_size)                                          \
  SACCADE_ABI_FIELD(saccade_ext_train_t, flags)                                                \
  SACCADE_ABI_FIELD(saccade_ext_train_t, begin)                                                \
  SACCADE_ABI_FIELD(saccade_ext_train_t, add)                                                  \
  SACCADE_ABI_FIELD(saccade_ext_train_t, fit)                                                  \
  SACCADE_ABI_SIZE(saccade_counter_t)                                                          \
  SACCADE_ABI_FIELD(saccade_counter_t, value)                                                  \
  SACCADE_ABI_FIELD(saccade_counter_t, name)                                                   \
  SACCADE_ABI_FIELD(saccade_counter_t, doc)                                                    \
  SACCADE_ABI_SIZE(saccade_ext_counters_t)                                                     \
  SACCADE_ABI_FIELD(saccade_ext_counters_t, struct_size)                                       \
  SACCADE_ABI_FIELD(saccade_ext_counters_t, count)                                             \
  SACCADE_ABI_FIELD(saccade_ext_counters_t, get)                                               \
  SACCADE_ABI_SIZE(saccade_ext_threads_t)                                                      \
  SACCADE_ABI_FIELD(saccade_ext_threads_t, struct_size)                                        \
  SACCADE_ABI_FIELD(saccade_ext_threads_t, count)                                              \
  SACCADE_ABI_CONST(SACCADE_ABI_MAJOR)                                                         \
  SACCADE_ABI_CONST(SACCADE_ABI_MINOR)                                                         \
  SACCADE_ABI_CONST(SACCADE_TRAIN_INCREMENTAL)                                                 \
  SACCADE_ABI_CONST(SACCADE_COUNTER_NAME_SIZE)                                                 \
  SACCADE_ABI_CONST(SACCADE_COUNTER_DOC_SIZE)                                                  \
  SACCADE_ABI_CONST(SACCADE_OK)                                                                \
  SACCADE_ABI_CONST(SACCADE_NO_OUTPUT)                                                         \
  SACCADE_ABI_CONST(SACCADE_END_OF_STREAM)                                                     \
  SACCADE_ABI_CONST(SACCADE_TRY_AGAIN)                                                         \
  SACCADE_ABI_CONST(SACCADE_ERROR_INVALID_ARGUMENT)                                            \
  SACCADE_ABI_CONST(SACCADE_ERROR_BAD_INPUT)                                                   \
  SACCADE_ABI_CONST(SACCADE_ERROR_UNSUPPORTED)                                                 \
  SACCADE_ABI_CONST(SACCADE_ERROR_IO)                                                          \
  SACCADE_ABI_CONST(SACCADE_ERROR_DEVICE)                                                      \
  SACCADE_ABI_CONST(SACCADE_ERROR_INTERNAL)                                                    \
  SACCADE_ABI_CONST(SACCADE_ERROR_OUT_OF_MEMORY)                                               \
  SACCADE_ABI_CONST(SACCADE_FRAME_ID_SIZE)                                                     \
  SACCADE_ABI_CONST(SACCADE_NAME_SIZE)                                                         \
  SACCADE_ABI_CONST(SACCADE_PIXEL_UNKNOWN)                                                     \
  SACCADE_ABI_CONST(SACCADE_PIXEL_GRAY8)                                                       \
  SACCADE_ABI_CONST(SACCADE_PIXEL_GRAY16)                                                      \
  SACCADE_ABI_CONST(SACCADE_PIXEL_GRAY32F)                                                     \
  SACCADE_ABI_CONST(SACCADE_PIXEL_RGB8)                                                        \
  SACCADE_ABI_CONST(SACCADE_PIXEL_BGR8)                                                        \
  SACCADE_ABI_CONST(SACCADE_PIXEL_DEPTH16)                                                     \
  SACCADE_ABI_CONST(SACCADE_PIXEL_DEPTH32F)                                                    \
  SACCADE_ABI_CONST(SACCADE_POINT_INTENSITY)                                                   \
  SACCADE_ABI_CONST(SACCADE_POINT_RGB)                                                         \
  SACCADE_ABI_CONST(SACCADE_POINT_RING)                                                        \
  SACCADE_ABI_CONST(SACCADE_OBJECT_HAS_BOX)                                                    \
  SACCADE_ABI_CONST(SACCADE_OBJECT_HAS_POSITION)                                               \
  SACCADE_ABI_CONST(SACCADE_OBJECT_MAX_ATTRIBUTES)                                             \
  SACCADE_ABI_CONST(SACCADE_PARAM_BOOL)                                                        \
  SACCADE_ABI_CONST(SACCADE_PARAM_INT)                                                         \
  SACCADE_ABI_CONST(SACCADE_PARAM_FLOAT)                                                       \
  SACCADE_ABI_CONST(SACCADE_PARAM_STRING)                                                      \
  SACCADE_ABI_CONST(SACCADE_PARAM_ENUM)                                                        \
  SACCADE_ABI_CONST(SACCADE_PARAM_PATH)                                                        \
  SACCADE_ABI_CONST(SACCADE_PARAM_FLOAT_LIST)                                                  \
  SACCADE_ABI_CONST(SACCADE_PARAM_REQUIRED)                                                    \
  SACCADE_ABI_CONST(SACCADE_PARAM_TUNABLE)                                                     \
  SACCADE_ABI_CONST(SACCADE_PARAM_HAS_MIN)                                                     \
  SACCADE_ABI_CONST(SACCADE_PARAM_HAS_MAX)                                                     \
  SACCADE_ABI_CONST(SACCADE_PORT_INPUT)                                                        \
  SACCADE_ABI_CONST(SACCADE_PORT_OUTPUT)                                                       \
  SACCADE_ABI_CONST(SACCADE_PORT_OPTIONAL)                                                     \
  SACCADE_ABI_CONST(SACCADE_KIND_SOURCE)                                                       \
  SACCADE_ABI_CONST(SACCADE_KIND_FILTER)                                                       \
  SACCADE_ABI_CONST(SACCADE_KIND_SINK)                                                         \
  SACCADE_ABI_CONST(SACCADE_NODE_DETERMINISTIC)                                                \
  SACCADE_ABI_CONST(SACCADE_NODE_SERIAL_INSTANCES)                                             \
  SACCADE_ABI_CONST(SACCADE_NODE_REALTIME)                                                     \
  SACCADE_ABI_CONST(SACCADE_LOG_DEBUG)                                                         \
  SACCADE_ABI_CONST(SACCADE_LOG_INFO)                                                          \
  SACCADE_ABI_CONST(SACCADE_LOG_WARNING)                                                       \
  SACCADE_ABI_CONST(SACCADE_LOG_ERROR)

#endif /* SACCADE_TESTS_ABI_LAYOUT_H */
