/* Saccade plugin ABI, version 1.
 *
 * The only contract between the Saccade host and a plugin library. Plain C99: no C++ types, no
 * exceptions, self pointer first. Frozen within a major version: a minor version only appends
 * fields at the end of structs that start with `struct_size`, adds new constants, or adds
 * extensions. See docs/abi.md for the full stability promise.
 *
 * Thread tags on every function:
 *   [main]        the host's control thread (loading, create, start, stop, reset, destroy)
 *   [process]     the thread currently running this node instance; the host never runs two
 *                 calls of one instance at the same time, but may move an instance between
 *                 threads from one call to the next
 *   [any-thread]  any thread, concurrently with any other call
 *
 * Reading a struct that starts with `struct_size`: a field may be read only if
 * `offsetof(field) + sizeof(field) <= struct_size`; use SACCADE_HAS_FIELD.
 */
#ifndef SACCADE_SACCADE_H
#define SACCADE_SACCADE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------
 * Versions
 * ------------------------------------------------------------------------------------------- */

#define SACCADE_ABI_MAJOR 1
#define SACCADE_ABI_MINOR 4
#define SACCADE_ABI_PATCH 0

typedef struct saccade_version {
  uint32_t major; /* a different major is incompatible: the host refuses the library */
  uint32_t minor; /* the host accepts any minor up to its own */
  uint32_t patch; /* bug fixes only; no effect on compatibility */
} saccade_version_t;

#define SACCADE_ABI_VERSION_INIT {SACCADE_ABI_MAJOR, SACCADE_ABI_MINOR, SACCADE_ABI_PATCH}

/* True if a struct of the given (reported) size contains `field` of `type`. */
#define SACCADE_HAS_FIELD(ptr, type, field) \
  ((ptr)->struct_size >= offsetof(type, field) + sizeof(((type *)0)->field))

/* ---------------------------------------------------------------------------------------------
 * Status codes. 0 = success, > 0 = informational, < 0 = error. Every function returning an error
 * must first report a message through saccade_host_t.set_error.
 * ------------------------------------------------------------------------------------------- */

typedef int32_t saccade_status_t;

enum {
  SACCADE_OK = 0,
  SACCADE_NO_OUTPUT = 1,     /* nothing produced this tick; not an error */
  SACCADE_END_OF_STREAM = 2, /* a source has no more data; the host stops calling process */
  SACCADE_TRY_AGAIN = 3,     /* a source has no data yet (live devices); call again later */

  SACCADE_ERROR_INVALID_ARGUMENT = -1, /* a parameter or call argument is wrong */
  SACCADE_ERROR_BAD_INPUT = -2,        /* an input packet is malformed or of the wrong format */
  SACCADE_ERROR_UNSUPPORTED = -3,      /* valid request the node cannot serve */
  SACCADE_ERROR_IO = -4,               /* file or stream failure */
  SACCADE_ERROR_DEVICE = -5,           /* hardware absent, unplugged or misbehaving */
  SACCADE_ERROR_INTERNAL = -6,         /* a bug in the plugin */
  SACCADE_ERROR_OUT_OF_MEMORY = -7     /* an allocation failed */
};

/* ---------------------------------------------------------------------------------------------
 * Type ids of the core payloads. Third parties may define their own type ids under their own
 * reverse-DNS prefix and carry them as blobs.
 * ------------------------------------------------------------------------------------------- */

#define SACCADE_TYPE_IMAGE "saccade.image"
#define SACCADE_TYPE_AUDIO "saccade.audio"
#define SACCADE_TYPE_POINTS "saccade.points"
#define SACCADE_TYPE_OBJECTS "saccade.objects"
#define SACCADE_TYPE_VECTOR "saccade.vector"
#define SACCADE_TYPE_TEXT "saccade.text"

/* Fixed capacities of inline strings (including the terminating NUL). */
#define SACCADE_FRAME_ID_SIZE 64
#define SACCADE_NAME_SIZE 32

/* ---------------------------------------------------------------------------------------------
 * Payloads. A packet's payload is one of these structs, chosen by the packet's type id. The
 * producer fills it between allocation and returning from process; afterwards it is read-only
 * for everyone.
 * ------------------------------------------------------------------------------------------- */

typedef enum saccade_pixel_format {
  SACCADE_PIXEL_UNKNOWN = 0,
  SACCADE_PIXEL_GRAY8 = 1,    /* uint8 */
  SACCADE_PIXEL_GRAY16 = 2,   /* uint16 */
  SACCADE_PIXEL_GRAY32F = 3,  /* float32; saliency maps and biases use this */
  SACCADE_PIXEL_RGB8 = 4,     /* uint8 x 3, R first */
  SACCADE_PIXEL_BGR8 = 5,     /* uint8 x 3, B first (OpenCV order) */
  SACCADE_PIXEL_DEPTH16 = 6,  /* uint16 depth in millimetres; 0 = no reading */
  SACCADE_PIXEL_DEPTH32F = 7  /* float32 depth in metres; NaN = no reading */
} saccade_pixel_format_t;

/* Pinhole camera model, in pixels of the image it is attached to. */
typedef struct saccade_intrinsics {
  double fx; /* focal length along x */
  double fy; /* focal length along y */
  double cx; /* principal point x */
  double cy; /* principal point y */
} saccade_intrinsics_t;

typedef struct saccade_image {
  uint32_t struct_size;
  uint32_t width;
  uint32_t height;
  /* Bytes from the start of one row to the next; >= width * bytes per pixel. May be padded:
   * readers must always honour it. */
  uint32_t stride;
  int32_t format; /* saccade_pixel_format_t */
  /* Row 0 first. Writable by the producer only. */
  uint8_t *data;
  /* Non-zero when `intrinsics` is valid. */
  uint32_t has_intrinsics;
  saccade_intrinsics_t intrinsics;
} saccade_image_t;

typedef struct saccade_audio {
  uint32_t struct_size;
  uint32_t sample_rate; /* Hz */
  uint32_t channels;
  uint32_t frames; /* samples per channel */
  /* frames * channels float32 samples, interleaved, nominally in [-1, 1]. */
  float *data;
} saccade_audio_t;

/* Optional point fields (x, y, z are always present). */
enum {
  SACCADE_POINT_INTENSITY = 1u << 0, /* float32 at offset_intensity (reflectance, intensity) */
  SACCADE_POINT_RGB = 1u << 1,       /* uint8 r, g, b, a at offset_rgb */
  SACCADE_POINT_RING = 1u << 2       /* uint16 scan line / slice index at offset_ring */
};

/* Point clouds, in the spirit of ROS sensor_msgs/PointCloud2. Each point starts with float32
 * x, y, z in metres (offsets 0, 4, 8); invalid points of an organized cloud have NaN x, y, z. */
typedef struct saccade_points {
  uint32_t struct_size;
  uint32_t count;  /* number of points = width * height */
  uint32_t width;  /* points per row; count for an unorganized cloud */
  uint32_t height; /* rows; 1 for an unorganized cloud */
  uint32_t fields; /* SACCADE_POINT_* bits present */
  uint32_t point_stride;     /* bytes from one point to the next */
  uint32_t offset_intensity; /* byte offset in a point; valid when the bit is set */
  uint32_t offset_rgb;
  uint32_t offset_ring;
  uint8_t *data; /* count * point_stride bytes */
} saccade_points_t;

enum {
  SACCADE_OBJECT_HAS_BOX = 1u << 0,      /* `box` is valid */
  SACCADE_OBJECT_HAS_POSITION = 1u << 1  /* `position` is valid */
};

#define SACCADE_OBJECT_MAX_ATTRIBUTES 8

typedef struct saccade_attribute {
  char name[SACCADE_NAME_SIZE]; /* e.g. "attention", "interest", "distance" */
  float value;
} saccade_attribute_t;

/* One detected or tracked object. Fixed size; a later minor may append fields, so step through
 * saccade_objects_t.items by its `item_size`, never by sizeof. */
typedef struct saccade_object {
  int64_t id;                    /* stable track id, or -1 */
  char label[SACCADE_NAME_SIZE]; /* class label, may be empty */
  float score;                   /* detector confidence or saliency, node-defined */
  uint32_t flags;                /* SACCADE_OBJECT_* bits */
  float box[4];                  /* x, y, width, height in pixels of the frame `frame_id` */
  float position[3];             /* x, y, z in metres in `frame_id` */
  uint32_t attribute_count;      /* <= SACCADE_OBJECT_MAX_ATTRIBUTES */
  saccade_attribute_t attributes[SACCADE_OBJECT_MAX_ATTRIBUTES];
} saccade_object_t;

typedef struct saccade_objects {
  uint32_t struct_size;
  uint32_t count;     /* objects in use; the producer sets it, <= capacity */
  uint32_t capacity;  /* objects allocated */
  uint32_t item_size; /* bytes from one object to the next */
  saccade_object_t *items;
} saccade_objects_t;

/* Float vector: features, scores, pan/tilt commands. */
typedef struct saccade_vector {
  uint32_t struct_size;
  uint32_t count;
  float *data;
  /* NULL, or count names of SACCADE_NAME_SIZE bytes each (NUL-terminated), element i at
   * names + i * SACCADE_NAME_SIZE. */
  char *names;
} saccade_vector_t;

/* UTF-8 text: labels, spoken commands. */
typedef struct saccade_text {
  uint32_t struct_size;
  uint32_t length;   /* bytes, without the terminating NUL; <= capacity */
  uint32_t capacity; /* most bytes of text data can hold, not counting the NUL after them */
  char *data;        /* capacity + 1 bytes; always NUL-terminated at data[length] */
} saccade_text_t;

/* Opaque bytes for third-party type ids. */
typedef struct saccade_blob {
  uint32_t struct_size;
  uint32_t size;
  uint8_t *data;
} saccade_blob_t;

/* ---------------------------------------------------------------------------------------------
 * Packets. Owned and reference-counted by the host. A packet passed as input is read-only and
 * valid for the duration of the call; to keep it longer, retain it and release it later.
 * ------------------------------------------------------------------------------------------- */

typedef struct saccade_packet {
  uint32_t struct_size;
  const char *type;     /* type id, e.g. SACCADE_TYPE_IMAGE; static for the packet's life */
  int64_t timestamp_ns; /* capture time; monotonic per stream */
  uint64_t seq;         /* per-output-port sequence number, set by the host */
  char frame_id[SACCADE_FRAME_ID_SIZE]; /* coordinate frame / sensor name, NUL-terminated */
  /* Points to the payload struct for `type` (saccade_image_t, ..., saccade_blob_t). */
  void *payload;
  void *host_data; /* reserved for the host */
} saccade_packet_t;

/* ---------------------------------------------------------------------------------------------
 * Parameters
 * ------------------------------------------------------------------------------------------- */

typedef enum saccade_param_type {
  SACCADE_PARAM_BOOL = 1,
  SACCADE_PARAM_INT = 2,        /* int64 */
  SACCADE_PARAM_FLOAT = 3,      /* double */
  SACCADE_PARAM_STRING = 4,     /* UTF-8 */
  SACCADE_PARAM_ENUM = 5,       /* one of enum_labels; value carries index and label */
  SACCADE_PARAM_PATH = 6,       /* file system path; the host resolves it before create */
  SACCADE_PARAM_FLOAT_LIST = 7  /* array of double */
} saccade_param_type_t;

/* A parameter value. Which members are meaningful depends on `type`:
 * BOOL: b; INT: i; FLOAT: f; STRING, PATH: s; ENUM: i (index) and s (label);
 * FLOAT_LIST: list and count. */
typedef struct saccade_value {
  int32_t type; /* saccade_param_type_t */
  bool b;
  int64_t i;
  double f;
  const char *s;
  const double *list;
  uint32_t count;
} saccade_value_t;

enum {
  SACCADE_PARAM_REQUIRED = 1u << 0, /* no default: the config must give a value */
  SACCADE_PARAM_TUNABLE = 1u << 1,  /* may change while running (saccade.ext.tunable) */
  SACCADE_PARAM_HAS_MIN = 1u << 2,  /* `min` is a bound (numbers, each list element) */
  SACCADE_PARAM_HAS_MAX = 1u << 3   /* `max` is a bound (numbers, each list element) */
};

typedef struct saccade_param_desc {
  uint32_t struct_size;
  const char *name; /* [a-z][a-z0-9_]*, unique within the node */
  int32_t type;     /* saccade_param_type_t */
  uint32_t flags;   /* SACCADE_PARAM_* */
  saccade_value_t default_value; /* ignored when REQUIRED; ENUM: `i` is the default index */
  double min;  /* inclusive; valid with HAS_MIN */
  double max;  /* inclusive; valid with HAS_MAX */
  double step; /* UI hint, 0 = none; not enforced */
  const char *unit; /* "px", "ms", "m", "Hz", ...; NULL or "" when unitless */
  const char *const *enum_labels; /* ENUM: enum_count labels */
  uint32_t enum_count;
  uint32_t list_min_count; /* FLOAT_LIST: minimum number of elements */
  uint32_t list_max_count; /* FLOAT_LIST: maximum number of elements, 0 = unbounded */
  const char *doc;  /* one or two sentences for `saccade inspect` */
} saccade_param_desc_t;

/* ---------------------------------------------------------------------------------------------
 * Ports
 * ------------------------------------------------------------------------------------------- */

typedef enum saccade_port_direction {
  SACCADE_PORT_INPUT = 1,
  SACCADE_PORT_OUTPUT = 2
} saccade_port_direction_t;

enum {
  SACCADE_PORT_OPTIONAL = 1u << 0 /* an input that may stay unconnected */
};

typedef struct saccade_port_desc {
  uint32_t struct_size;
  const char *name;  /* [a-z][a-z0-9_]*, unique within the node */
  int32_t direction; /* saccade_port_direction_t */
  const char *type;  /* type id, e.g. SACCADE_TYPE_IMAGE */
  /* Image ports: the pixel formats accepted (input) or possibly produced (output);
   * format_count 0 = any. Ignored for other types. */
  const int32_t *formats;
  uint32_t format_count;
  uint32_t flags; /* SACCADE_PORT_* */
  const char *doc;
} saccade_port_desc_t;

/* ---------------------------------------------------------------------------------------------
 * Node descriptors: static data, readable without creating an instance, valid from init until
 * deinit.
 * ------------------------------------------------------------------------------------------- */

typedef enum saccade_node_kind {
  SACCADE_KIND_SOURCE = 1, /* no inputs; produces packets (drivers, file readers) */
  SACCADE_KIND_FILTER = 2, /* inputs and outputs */
  SACCADE_KIND_SINK = 3    /* inputs only (writers, displays) */
} saccade_node_kind_t;

enum {
  /* Identical inputs and params give identical outputs, byte for byte. */
  SACCADE_NODE_DETERMINISTIC = 1u << 0,
  /* Instances share state (a non-reentrant library): the host never runs two instances of
   * this node at the same time. Without it, different instances may run concurrently. */
  SACCADE_NODE_SERIAL_INSTANCES = 1u << 1,
  /* The node needs a real-time clock or device; it cannot be replayed faster than real time. */
  SACCADE_NODE_REALTIME = 1u << 2,
  /* (ABI 1.1) A filter that also runs with no input, like a device whose inputs only steer it
   * (a pan-tilt camera and its commands): when none of its inputs is connected through an edge
   * without delay, the host steps it like a source. Its inputs must then all be optional. */
  SACCADE_NODE_STEPPED = 1u << 3
};

typedef struct saccade_node_descriptor {
  uint32_t struct_size;
  /* Permanent reverse-DNS id, [a-z0-9_.-], e.g. "saccade.saliency.spectral_residual".
   * Third parties use their own prefix ("org.example.foo"). */
  const char *id;
  const char *name;    /* human-readable name */
  const char *version; /* SemVer 2.0 of this node, e.g. "1.2.0" */
  const char *summary; /* one line */
  const char *vendor;
  const char *license; /* SPDX expression, e.g. "Apache-2.0" */
  int32_t kind;        /* saccade_node_kind_t */
  const char *const *tags; /* tag_count tags, e.g. "saliency" */
  uint32_t tag_count;
  const char *paper; /* reference of the method implemented, or NULL */
  uint32_t flags;    /* SACCADE_NODE_* */
  /* Inputs and outputs in one list; a port's index in process() is its position among the
   * ports of its own direction. */
  const saccade_port_desc_t *const *ports;
  uint32_t port_count;
  const saccade_param_desc_t *const *params;
  uint32_t param_count;
} saccade_node_descriptor_t;

/* ---------------------------------------------------------------------------------------------
 * Host services, given to each node instance at create. The pointer and everything it points
 * to stay valid until the instance is destroyed. Each instance gets its own.
 * ------------------------------------------------------------------------------------------- */

typedef enum saccade_log_level {
  SACCADE_LOG_DEBUG = 0,
  SACCADE_LOG_INFO = 1,
  SACCADE_LOG_WARNING = 2,
  SACCADE_LOG_ERROR = 3
} saccade_log_level_t;

typedef struct saccade_host saccade_host_t;

struct saccade_host {
  uint32_t struct_size;
  saccade_version_t abi_version; /* the ABI the host implements */
  const char *host_name;         /* e.g. "saccade 0.1.0" */
  void *host_data;               /* reserved for the host */

  /* Writes a log line attributed to this instance. Plugins never write to stdout.
   * [any-thread] */
  void (*log)(const saccade_host_t *host, int32_t level, const char *message);

  /* Records the message of the error about to be returned (the host copies it). Must be called
   * before any function returns a negative status. [any-thread] */
  void (*set_error)(const saccade_host_t *host, const char *message);

  /* Allocate an output packet for output port `port` (index among outputs), with one reference
   * owned by the caller. Its type is the port's; timestamp_ns and frame_id are pre-filled from
   * the triggering input (sources: timestamp 0, frame_id ""), seq by the host. Returns NULL
   * (with the error set) if the port index, type or sizes are invalid or memory is exhausted.
   * The buffers come from per-port pools: in steady state nothing is allocated. [process] */
  saccade_packet_t *(*alloc_image)(const saccade_host_t *host, uint32_t port, uint32_t width,
                                   uint32_t height, int32_t format);
  saccade_packet_t *(*alloc_audio)(const saccade_host_t *host, uint32_t port,
                                   uint32_t sample_rate, uint32_t channels, uint32_t frames);
  /* `fields`: SACCADE_POINT_* bits; the host chooses the layout and fills the offsets. */
  saccade_packet_t *(*alloc_points)(const saccade_host_t *host, uint32_t port, uint32_t width,
                                    uint32_t height, uint32_t fields);
  /* count starts at 0. */
  saccade_packet_t *(*alloc_objects)(const saccade_host_t *host, uint32_t port,
                                     uint32_t capacity);
  /* with_names: allocate the names block, zero-filled. */
  saccade_packet_t *(*alloc_vector)(const saccade_host_t *host, uint32_t port, uint32_t count,
                                    bool with_names);
  /* `capacity` bytes of text, plus the NUL; length starts at 0. */
  saccade_packet_t *(*alloc_text)(const saccade_host_t *host, uint32_t port, uint32_t capacity);
  /* For ports whose type is not a core type. */
  saccade_packet_t *(*alloc_blob)(const saccade_host_t *host, uint32_t port, uint32_t size);

  /* Adds a reference to a packet (to keep an input past the call). [any-thread] */
  void (*retain)(const saccade_host_t *host, const saccade_packet_t *packet);
  /* Drops a reference; the packet returns to its pool at zero. [any-thread] */
  void (*release)(const saccade_host_t *host, const saccade_packet_t *packet);

  /* Current time of the graph's clock in ns: wall-clock in live mode, the replayed stream's time
   * in replay mode. [any-thread] */
  int64_t (*now_ns)(const saccade_host_t *host);

  /* Resolves a path relative to the configuration file's directory into `out` (NUL-terminated).
   * Returns SACCADE_OK, or an error if it does not fit in `out_size`. Path params are already
   * resolved; this is for paths found in files the node reads. [any-thread] */
  saccade_status_t (*resolve_path)(const saccade_host_t *host, const char *path, char *out,
                                   uint32_t out_size);

  /* Reports progress of a long operation (loading a model, training), fraction in [0, 1] or
   * negative when unknown. [any-thread] */
  void (*progress)(const saccade_host_t *host, double fraction, const char *message);

  /* Returns the host extension with this id (e.g. SACCADE_EXT_THREADS) or NULL. [any-thread] */
  const void *(*get_extension)(const saccade_host_t *host, const char *id);
};

/* ---------------------------------------------------------------------------------------------
 * Node instances
 * ------------------------------------------------------------------------------------------- */

/* All packets an input received for this call, oldest first. For the `window` sync policy
 * there may be several; otherwise 0 or 1. count 0: an optional input that is unconnected or has
 * nothing for this tick. */
typedef struct saccade_input {
  uint32_t count;
  const saccade_packet_t *const *packets;
} saccade_input_t;

typedef struct saccade_process_args {
  uint32_t struct_size;
  /* Indexed by input port index (declaration order among inputs). */
  const saccade_input_t *inputs;
  uint32_t input_count;
  /* Indexed by output port index; all NULL on entry. The node stores at most one packet per
   * output (allocated from the host, or a retained input forwarded unchanged) and gives its
   * reference to the host. NULL = nothing on that port this tick. On an error return the host
   * releases whatever was stored. */
  saccade_packet_t **outputs;
  uint32_t output_count;
  /* Timestamp of the trigger packet (sources: the graph clock). */
  int64_t timestamp_ns;
} saccade_process_args_t;

typedef struct saccade_node saccade_node_t;

struct saccade_node {
  uint32_t struct_size;
  void *node_data; /* the plugin's instance state */

  /* Prepares for the first process call (open devices, files). [main] */
  saccade_status_t (*start)(const saccade_node_t *self);

  /* Consumes inputs, produces outputs. Never called concurrently on one instance. Returns
   * SACCADE_OK, an informational status or an error (with set_error called first). An error
   * must leave the instance usable: stop, reset and destroy remain valid. [process] */
  saccade_status_t (*process)(const saccade_node_t *self, const saccade_process_args_t *args);

  /* Ends processing (close devices, flush files); start may be called again. [main] */
  saccade_status_t (*stop)(const saccade_node_t *self);

  /* Forgets all state carried between frames (previous frames, tracks, filter state), as if
   * just started. Called between stop and start, or while started. [main] */
  saccade_status_t (*reset)(const saccade_node_t *self);

  /* Releases everything, including retained packets. `self` is invalid afterwards. [main] */
  void (*destroy)(const saccade_node_t *self);

  /* Returns the node extension with this id (e.g. "saccade.ext.state/1") or NULL. [any-thread] */
  const void *(*get_extension)(const saccade_node_t *self, const char *id);
};

/* ---------------------------------------------------------------------------------------------
 * Factories and the entry point
 * ------------------------------------------------------------------------------------------- */

#define SACCADE_NODE_FACTORY_ID "saccade.factory.node/1"

typedef struct saccade_node_factory saccade_node_factory_t;

struct saccade_node_factory {
  uint32_t struct_size;

  /* Number of nodes this library provides. [main] */
  uint32_t (*count)(const saccade_node_factory_t *factory);

  /* Descriptor of node `index` < count, or NULL. [main] */
  const saccade_node_descriptor_t *(*descriptor)(const saccade_node_factory_t *factory,
                                                 uint32_t index);

  /* Creates an instance of node `id`. `params` holds one value per descriptor param, in
   * descriptor order, already checked by the host against type and range and with defaults
   * filled in; strings and lists are valid only during the call. The plugin checks rules
   * across params. On failure returns NULL after calling host->set_error. [main] */
  const saccade_node_t *(*create)(const saccade_node_factory_t *factory, const char *id,
                                  const saccade_host_t *host, const saccade_value_t *params,
                                  uint32_t param_count);
};

typedef struct saccade_entry {
  uint32_t struct_size;
  saccade_version_t abi_version; /* SACCADE_ABI_VERSION_INIT when built */
  const char *library_name;      /* e.g. "saccade-image" */
  const char *library_version;   /* SemVer */

  /* Initializes the library; `library_path` is the file it was loaded from. Re-entrant and
   * reference-counted: each successful init is paired with one deinit. Must be fast and must
   * not touch devices: it is called to scan the plugin path. [main] */
  bool (*init)(const char *library_path);

  /* [main] */
  void (*deinit)(void);

  /* Returns the factory with this id (SACCADE_NODE_FACTORY_ID) or NULL. Valid between init and
   * deinit. [main] */
  const void *(*get_factory)(const char *factory_id);
} saccade_entry_t;

/* The one symbol a plugin library exports. */
#define SACCADE_ENTRY_SYMBOL "saccade_entry"

#if defined(_WIN32)
#define SACCADE_EXPORT __declspec(dllexport)
#else
#define SACCADE_EXPORT __attribute__((visibility("default")))
#endif

/* Each plugin library defines exactly this object:
 *   SACCADE_EXPORT const saccade_entry_t saccade_entry = {sizeof(saccade_entry_t), ...}; */
SACCADE_EXPORT extern const saccade_entry_t saccade_entry;

/* ---------------------------------------------------------------------------------------------
 * Node extensions (ABI 1.2; counters 1.3). A node offers one by returning a pointer to a static
 * struct from saccade_node_t.get_extension; the pointer stays valid until the instance is
 * destroyed. Each struct starts with `struct_size`, so a later revision of the same id may only
 * append members. Functions tagged [main] are never called concurrently with another call on
 * the same instance; [any-thread] ones may be.
 * ------------------------------------------------------------------------------------------- */

/* State: the node's trained model as a file. A node whose descriptor has a PATH param that
 * loads a model at create reads exactly the files `save` writes. */
#define SACCADE_EXT_STATE "saccade.ext.state/1"

typedef struct saccade_ext_state {
  uint32_t struct_size;

  /* Name of the node's PATH param that loads a model at create (e.g. "model"; an empty value
   * means no model), so that tools can say how to use a saved model; NULL if the node has
   * none. */
  const char *model_param;

  /* Writes the node's current model (trained or loaded) to the file `path`, replacing it.
   * Returns SACCADE_OK; SACCADE_ERROR_INVALID_ARGUMENT (message set) if the node has no model
   * yet; SACCADE_ERROR_IO (message naming the path) if the file cannot be written. [main] */
  saccade_status_t (*save)(const saccade_node_t *self, const char *path);

  /* Replaces the node's model by the one in the file `path`; process then uses it. On any error
   * the previous model stays in use: SACCADE_ERROR_IO if the file cannot be read,
   * SACCADE_ERROR_BAD_INPUT if it is not a model of this node (message naming the path and what
   * was expected). Called between create and start, or between stop and start. [main] */
  saccade_status_t (*load)(const saccade_node_t *self, const char *path);
} saccade_ext_state_t;

/* Train: fit the node's model on labeled samples. A session is begin, add for each sample,
 * fit; it runs between create and start, or between stop and start. After a successful fit,
 * process uses the new model and saccade.ext.state/1 (which a trainable node also offers)
 * saves it. How a host reads a prediction from process (for evaluation): from the node's first
 * output, a vector of class_count scores in class order (the prediction is the largest), a text
 * holding a class name, or objects whose highest-scoring item's label is a class name. */
#define SACCADE_EXT_TRAIN "saccade.ext.train/1"

enum {
  /* The node learns from each sample as it is added (an online learner such as a perceptron),
   * so their order matters: the host presents them in a seeded random order and may present
   * the training set several times between begin and fit. Without this flag the node keeps
   * what it needs of every sample and learns in fit; the order does not matter. */
  SACCADE_TRAIN_INCREMENTAL = 1u << 0
};

typedef struct saccade_ext_train {
  uint32_t struct_size;
  uint32_t flags; /* SACCADE_TRAIN_* */

  /* Starts a training session, forgetting the samples of any earlier one (the current model,
   * if any, stays in use until fit succeeds). `class_names`: class_count >= 2 UTF-8 names,
   * valid only during the call; a sample's label is an index into them. `sample_count`: how
   * many samples add will be given (per pass), or 0 if unknown; a hint for reserving memory.
   * [main] */
  saccade_status_t (*begin)(const saccade_node_t *self, const char *const *class_names,
                            uint32_t class_count, uint32_t sample_count);

  /* Adds one labeled sample: `inputs` has one entry per input port, indexed and filled like
   * saccade_process_args_t.inputs (an optional input may have count 0). Packets are valid only
   * during the call; the node copies what it needs (or retains them). `label` < class_count.
   * Returns SACCADE_ERROR_BAD_INPUT (message naming the port and what was wrong, e.g. a vector
   * length differing from the first sample's) for a sample the node cannot use. [main] */
  saccade_status_t (*add)(const saccade_node_t *self, const saccade_input_t *inputs,
                          uint32_t input_count, uint32_t label);

  /* Fits the model on the samples added since begin and ends the session. Reports progress
   * through saccade_host_t.progress on long fits. On failure (e.g. a class without samples)
   * sets the error message and keeps the previous model. [main] */
  saccade_status_t (*fit)(const saccade_node_t *self);
} saccade_ext_train_t;

/* Counters: the node's health figures (bad telegrams, dropped frames, reconnects), which the
 * host reads while the node runs and shows in its run summary. The set of counters and their
 * order are fixed from create to destroy; only values change. A value counts events since
 * create: stop, start and reset do not clear it. Values are read without locking the node, so
 * a value may lag the node by a moment but is never torn (the node keeps atomics). (ABI 1.3) */
#define SACCADE_EXT_COUNTERS "saccade.ext.counters/1"

#define SACCADE_COUNTER_NAME_SIZE 32
#define SACCADE_COUNTER_DOC_SIZE 96

typedef struct saccade_counter {
  uint64_t value;
  /* Short name, unique within the node, NUL-terminated, made of [a-z0-9_] (e.g. "bad_crc");
   * the host shows it as "<node>.<name>". */
  char name[SACCADE_COUNTER_NAME_SIZE];
  /* One line saying what is counted (e.g. "telegrams dropped for a wrong CRC-16"),
   * NUL-terminated, may be empty. */
  char doc[SACCADE_COUNTER_DOC_SIZE];
} saccade_counter_t;

typedef struct saccade_ext_counters {
  uint32_t struct_size;

  /* Number of counters; the same for every call on an instance. [any-thread] */
  uint32_t (*count)(const saccade_node_t *self);

  /* Fills `out` with counter `index` < count and returns true; returns false and leaves `out`
   * unchanged if `index` >= count or `out` is NULL. [any-thread] */
  bool (*get)(const saccade_node_t *self, uint32_t index, saccade_counter_t *out);
} saccade_ext_counters_t;

/* ---------------------------------------------------------------------------------------------
 * Host extensions (ABI 1.4). A plugin asks for one with saccade_host_t.get_extension; the host
 * returns a pointer to a struct valid until the instance is destroyed, or NULL when it does not
 * offer the extension. Each struct starts with `struct_size`, as node extensions do.
 * ------------------------------------------------------------------------------------------- */

/* Threads: the host's thread budget. The host runs nodes on its own threads (`--threads`, the
 * config's `threads`) and parallelizes across nodes. A node whose library keeps a worker pool of
 * its own (OpenCV, OpenMP, TBB) sizes that pool to at most `count`, so the process uses the
 * threads the user gave it and no more; the SDK's saccade/opencv.hpp does this for OpenCV. A
 * host that sets no budget (one node run on files, the validator) does not offer it. (ABI 1.4) */
#define SACCADE_EXT_THREADS "saccade.ext.threads/1"

typedef struct saccade_ext_threads {
  uint32_t struct_size;

  /* Threads the host runs nodes on, at least 1; the same for every call on a host. With 1, a
   * node runs all its work on the thread that calls it. [any-thread] */
  uint32_t (*count)(const saccade_host_t *host);
} saccade_ext_threads_t;

/* Planned extension ids (defined by later minor versions of this header):
 * "saccade.ext.tunable/1" change TUNABLE params while running
 * "saccade.ext.control/1" commands to actuators */

#ifdef __cplusplus
}
#endif

#endif /* SACCADE_SACCADE_H */
