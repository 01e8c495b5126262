/* rigcook/rigcook.h: the engine import hook. A plain C API, versioned, that an
 * engine links (librigcook.so) or loads at run time to clone a rig onto one
 * mesh or cook a whole manifest from its own import callback.
 *
 * A context holds the plugin registry and the options; it is not thread-safe,
 * but separate contexts are independent. Every call returns a rigcook_status;
 * the messages of the last call (warnings and the error) stay readable until
 * the next call on the same context, and are also sent to the message
 * callback as they happen. No C++ type and no exception crosses this API.
 * Structs carry their own size first, so that a newer library accepts an
 * older caller's structs.
 *
 * Example: an engine's import callback for a static character mesh.
 *
 *   #include <stdio.h>
 *   #include "rigcook/rigcook.h"
 *
 *   static void print_message(void* user, rigcook_severity severity, const char* text) {
 *     (void)user;
 *     fprintf(stderr, "%s: %s\n", severity == RIGCOOK_SEVERITY_ERROR ? "error" : "note", text);
 *   }
 *
 *   int import_character(const char* mesh_path, const char* landmarks_path, const char* out_glb) {
 *     if (rigcook_api_version() != RIGCOOK_API_VERSION) return -1;  // built against another header
 *     const char* folders[] = {"/opt/engine/rigcook/plugins"};
 *     rigcook_context_desc desc = RIGCOOK_CONTEXT_DESC_INIT;
 *     desc.plugin_folders = folders;
 *     desc.plugin_folder_count = 1;
 *     desc.on_message = print_message;
 *     rigcook_context* context = NULL;
 *     if (rigcook_context_create(&desc, &context) != RIGCOOK_OK) return -1;
 *
 *     rigcook_clone_desc clone = RIGCOOK_CLONE_DESC_INIT;
 *     clone.reference = "characters/hero.glb";            // rigged and animated
 *     clone.reference_landmarks = "characters/hero.landmarks.json";
 *     clone.target = mesh_path;                           // static mesh: .obj, .glb, .gltf
 *     clone.target_landmarks = landmarks_path;
 *     clone.output = out_glb;                             // Draco GLB, written atomically
 *     const rigcook_status status = rigcook_clone(context, &clone);
 *     if (status != RIGCOOK_OK) fprintf(stderr, "rigcook: %s\n", rigcook_last_error(context));
 *
 *     rigcook_cook_result cooked = RIGCOOK_COOK_RESULT_INIT;  // or a whole manifest at once
 *     if (rigcook_cook_manifest(context, "characters/crowd.manifest.json", &cooked) == RIGCOOK_ERROR_PARTIAL)
 *       fprintf(stderr, "%u of %u variants failed; see %s\n", cooked.failed, cooked.variants, cooked.summary_path);
 *
 *     rigcook_context_destroy(context);
 *     return status == RIGCOOK_OK ? 0 : -1;
 *   }
 */
#ifndef RIGCOOK_RIGCOOK_H_
#define RIGCOOK_RIGCOOK_H_

#include <stddef.h>
#include <stdint.h>

#if defined(RIGCOOK_C_API_BUILD)
#define RIGCOOK_API __attribute__((visibility("default")))
#else
#define RIGCOOK_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever a struct or function here changes incompatibly. */
#define RIGCOOK_API_VERSION 1u

typedef enum rigcook_status {
  RIGCOOK_OK = 0,
  RIGCOOK_ERROR_INVALID_ARGUMENT = 1, /* a null pointer, a struct of unknown size, a bad option */
  RIGCOOK_ERROR_INPUT = 2,            /* an input file is missing, malformed or unusable */
  RIGCOOK_ERROR_IO = 3,               /* an output cannot be written */
  RIGCOOK_ERROR_PARTIAL = 4,          /* a cook finished but some variants failed */
  RIGCOOK_ERROR_UNSUPPORTED = 5,      /* no plugin handles the file */
  RIGCOOK_ERROR_INTERNAL = 6
} rigcook_status;

typedef enum rigcook_severity {
  RIGCOOK_SEVERITY_INFO = 0,
  RIGCOOK_SEVERITY_WARNING = 1,
  RIGCOOK_SEVERITY_ERROR = 2
} rigcook_severity;

/* Receives every message as it happens, "file: object: what". */
typedef void (*rigcook_message_fn)(void* user, rigcook_severity severity, const char* message);

typedef struct rigcook_context rigcook_context;

typedef struct rigcook_context_desc {
  uint32_t struct_size;                /* sizeof(rigcook_context_desc) */
  const char* const* plugin_folders;   /* searched first, then RIGCOOK_PLUGIN_PATH, then plugins/ beside librigcook */
  size_t plugin_folder_count;
  int jobs;                            /* cook threads; 0: every core */
  int force;                           /* nonzero: cook even unchanged variants */
  const char* cache_dir;               /* shared content-addressed cook cache, or NULL */
  rigcook_message_fn on_message;       /* or NULL */
  void* user;                          /* passed to on_message */
} rigcook_context_desc;
#define RIGCOOK_CONTEXT_DESC_INIT {sizeof(rigcook_context_desc), NULL, 0, 0, 0, NULL, NULL, NULL}

typedef struct rigcook_clone_desc {
  uint32_t struct_size;             /* sizeof(rigcook_clone_desc) */
  const char* reference;            /* rigged, animated .glb or .gltf */
  const char* reference_landmarks;  /* NULL: beside the reference, .landmarks.json */
  const char* target;               /* static mesh */
  const char* target_landmarks;     /* NULL: beside the target */
  const char* output;               /* .glb */
  const char* report;               /* JSON report, or NULL */
} rigcook_clone_desc;
#define RIGCOOK_CLONE_DESC_INIT {sizeof(rigcook_clone_desc), NULL, NULL, NULL, NULL, NULL, NULL}

typedef struct rigcook_cook_result {
  uint32_t struct_size; /* sizeof(rigcook_cook_result) */
  uint32_t variants, cooked, skipped, from_cache, failed;
  double wall_seconds;
  const char* summary_path; /* cook_summary.json; valid until the next call on the context */
} rigcook_cook_result;
#define RIGCOOK_COOK_RESULT_INIT {sizeof(rigcook_cook_result), 0, 0, 0, 0, 0, 0.0, NULL}

/* The version the library was built with; compare with RIGCOOK_API_VERSION. */
RIGCOOK_API uint32_t rigcook_api_version(void);
/* The library's version string, e.g. "0.1.0". */
RIGCOOK_API const char* rigcook_version_string(void);

RIGCOOK_API rigcook_status rigcook_context_create(const rigcook_context_desc* desc, rigcook_context** context);
RIGCOOK_API void rigcook_context_destroy(rigcook_context* context);

/* Clones the reference's rig onto the target and writes the output. */
RIGCOOK_API rigcook_status rigcook_clone(rigcook_context* context, const rigcook_clone_desc* desc);
/* Cooks every variant of a manifest (SPEC.md); result may be NULL. */
RIGCOOK_API rigcook_status rigcook_cook_manifest(rigcook_context* context, const char* manifest_path,
                                                 rigcook_cook_result* result);

/* Messages of the last call: warnings and, on failure, the error last. */
RIGCOOK_API size_t rigcook_message_count(const rigcook_context* context);
RIGCOOK_API const char* rigcook_message(const rigcook_context* context, size_t index);
/* The last call's error, or "" after a success. */
RIGCOOK_API const char* rigcook_last_error(const rigcook_context* context);

#ifdef __cplusplus
}
#endif

#endif /* RIGCOOK_RIGCOOK_H_ */
