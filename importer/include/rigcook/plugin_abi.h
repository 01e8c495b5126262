/* rigcook/plugin_abi.h: the C ABI between the rigcook host and its plugins.
 *
 * A plugin is a shared library with a plugin.json beside it (name, version,
 * abi_version, library, kinds, extensions). The host reads plugin.json to list
 * plugins without loading them; when a plugin is needed it loads the library and
 * calls the one exported symbol, rigcook_plugin_entry, which returns a pointer to a
 * static rc_plugin. The host reads rc_plugin.abi_version before any other field
 * and refuses a mismatch.
 *
 * Only plain C types cross this boundary: no C++ types, no exceptions. A scene
 * crosses as an rc_scene, a tree of pointers and counts whose memory belongs to
 * the side that made it: the host's scenes live for the duration of the call;
 * a plugin's output scene lives until the host calls rc_plugin.release on it.
 *
 * Errors: a function returns RC_OK or another rc_status_code, and reports what
 * went wrong through rc_host.report (severity RC_SEVERITY_ERROR) first, naming the
 * file and the object. Warnings go through the same callback.
 *
 * Bump RIGCOOK_PLUGIN_ABI_VERSION on any change to a struct or signature below.
 */
#ifndef RIGCOOK_PLUGIN_ABI_H_
#define RIGCOOK_PLUGIN_ABI_H_

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RIGCOOK_PLUGIN_ABI_VERSION 1
#define RIGCOOK_PLUGIN_ENTRY_SYMBOL "rigcook_plugin_entry"

#if defined(_WIN32)
#define RIGCOOK_PLUGIN_EXPORT __declspec(dllexport)
#else
#define RIGCOOK_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

typedef enum rc_status_code {
  RC_OK = 0,
  RC_INVALID_ARGUMENT = 1,
  RC_INVALID_INPUT = 2,
  RC_NOT_FOUND = 3,
  RC_IO_ERROR = 4,
  RC_UNSUPPORTED = 5,
  RC_INTERNAL_ERROR = 6
} rc_status_code;

typedef enum rc_severity {
  RC_SEVERITY_INFO = 0,
  RC_SEVERITY_WARNING = 1,
  RC_SEVERITY_ERROR = 2
} rc_severity;

typedef enum rc_plugin_kind {
  RC_KIND_READER = 1u << 0,
  RC_KIND_PROCESSOR = 1u << 1,
  RC_KIND_WRITER = 1u << 2
} rc_plugin_kind;

/* What the host offers a plugin during a call. */
typedef struct rc_host {
  uint32_t abi_version;
  void* context;
  /* file and object may be NULL or empty; message is one line. */
  void (*report)(void* context, int32_t severity, const char* file, const char* object,
                 const char* message);
} rc_host;

/* Options are string pairs, e.g. {"draco.position_bits", "14"}. */
typedef struct rc_option {
  const char* key;
  const char* value;
} rc_option;

typedef struct rc_options {
  const rc_option* items;
  uint32_t count;
} rc_options;

/* ---- The scene, mirroring rigcook/scene.h field for field. ---- */

typedef struct rc_primitive {
  uint64_t vertex_count;
  const float* positions;  /* vertex_count * 3 */
  const float* normals;    /* vertex_count * 3, or NULL */
  const float* texcoords;  /* vertex_count * 2, or NULL */
  const uint16_t* joints;  /* vertex_count * 4, or NULL */
  const float* weights;    /* vertex_count * 4; NULL exactly when joints is NULL */
  uint64_t index_count;    /* a multiple of 3 */
  const uint32_t* indices;
  int32_t material; /* -1 for none */
} rc_primitive;

typedef struct rc_mesh {
  const char* name;
  uint32_t primitive_count;
  const rc_primitive* primitives;
} rc_mesh;

typedef struct rc_node {
  const char* name;
  int32_t parent;
  int32_t mesh;
  int32_t skin;
  uint32_t has_matrix; /* 1: matrix is the local transform; 0: TRS is */
  float translation[3];
  float rotation[4]; /* x, y, z, w */
  float scale[3];
  float matrix[16]; /* column-major */
} rc_node;

typedef struct rc_skin {
  const char* name;
  int32_t skeleton;
  uint32_t joint_count;
  const int32_t* joints;               /* joint_count node indices */
  const float* inverse_bind_matrices;  /* joint_count * 16, column-major */
} rc_skin;

typedef enum rc_animation_path {
  RC_PATH_TRANSLATION = 0,
  RC_PATH_ROTATION = 1,
  RC_PATH_SCALE = 2
} rc_animation_path;

typedef enum rc_interpolation {
  RC_INTERPOLATION_LINEAR = 0,
  RC_INTERPOLATION_STEP = 1,
  RC_INTERPOLATION_CUBICSPLINE = 2
} rc_interpolation;

typedef struct rc_channel {
  int32_t node;
  int32_t path;          /* rc_animation_path */
  int32_t interpolation; /* rc_interpolation */
  uint64_t key_count;
  const float* times;  /* key_count */
  uint64_t value_count; /* key_count * components (x3 for CUBICSPLINE) */
  const float* values;
} rc_channel;

typedef struct rc_animation {
  const char* name;
  uint32_t channel_count;
  const rc_channel* channels;
} rc_animation;

typedef struct rc_material {
  const char* name;
  const char* json; /* the glTF material object */
} rc_material;

typedef struct rc_json_object {
  const char* json; /* a glTF texture or sampler object */
} rc_json_object;

typedef struct rc_image {
  const char* name;
  const char* mime_type;
  uint64_t byte_count;
  const uint8_t* bytes;
} rc_image;

typedef struct rc_source_info {
  const char* path;
  const char* format;
  uint64_t file_bytes;
  uint32_t draco_compressed;
} rc_source_info;

typedef struct rc_scene {
  uint32_t node_count;
  const rc_node* nodes;
  uint32_t root_count;
  const int32_t* roots;
  uint32_t mesh_count;
  const rc_mesh* meshes;
  uint32_t skin_count;
  const rc_skin* skins;
  uint32_t animation_count;
  const rc_animation* animations;
  uint32_t material_count;
  const rc_material* materials;
  uint32_t texture_count;
  const rc_json_object* textures;
  uint32_t sampler_count;
  const rc_json_object* samplers;
  uint32_t image_count;
  const rc_image* images;
  rc_source_info source;
} rc_scene;

/* A scene a plugin made. owner is the plugin's; the host passes the whole
 * struct back to rc_plugin.release when it has copied the scene. */
typedef struct rc_scene_out {
  const rc_scene* scene;
  void* owner;
} rc_scene_out;

typedef struct rc_plugin {
  uint32_t abi_version; /* must stay the first field: checked before any other */
  uint32_t struct_size; /* sizeof(rc_plugin) as the plugin was built */
  const char* name;
  const char* version;
  uint32_t kinds; /* rc_plugin_kind bits */

  /* Reader: fill *out from the file at path. */
  int32_t (*read)(const rc_host* host, const char* path, const rc_options* options,
                  rc_scene_out* out);
  /* Processor: make *out from the input scenes. */
  int32_t (*process)(const rc_host* host, const rc_scene* const* inputs, uint32_t input_count,
                     const rc_options* options, rc_scene_out* out);
  /* Writer: serialize scene to path (the host renames it into place). */
  int32_t (*write)(const rc_host* host, const rc_scene* scene, const char* path,
                   const rc_options* options);
  /* Frees a scene this plugin returned through read or process. */
  void (*release)(rc_scene_out* out);
} rc_plugin;

typedef const rc_plugin* (*rc_plugin_entry_function)(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* RIGCOOK_PLUGIN_ABI_H_ */
