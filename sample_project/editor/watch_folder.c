/* rigcook-editor-watch: an example engine integration of the C import hook
 * (rigcook/rigcook.h), written in plain C as an editor would embed it. It
 * watches a folder and cooks each mesh that arrives there (NAME.obj, .glb or
 * .gltf with NAME.landmarks.json beside it) by cloning the reference's rig
 * onto it, into OUT_DIR/NAME.glb, re-cooking a mesh whenever it changes.
 *
 *   rigcook-editor-watch --reference REF.gltf --watch DIR --out OUT_DIR
 *                        [--reference-landmarks FILE] [--plugins DIR] [--once] [--interval-ms N]
 *
 * --once cooks what is there and exits (status 1 if any cook failed);
 * otherwise it polls every --interval-ms (default 500) until interrupted.
 * Polling keeps it portable; an editor would hook its own file watcher here.
 */
#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "rigcook/rigcook.h"

#define MAX_TRACKED 4096
#define PATH_BYTES 4096

typedef struct {
  char name[256];
  long long modified_ns; /* of the mesh and its landmarks, whichever is later */
} tracked_mesh;

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int signal_number) {
  (void)signal_number;
  stop_requested = 1;
}

static void print_message(void* user, rigcook_severity severity, const char* message) {
  (void)user;
  if (severity == RIGCOOK_SEVERITY_INFO) return;
  fprintf(stderr, "rigcook-editor-watch: %s: %s\n", severity == RIGCOOK_SEVERITY_ERROR ? "error" : "warning", message);
}

static long long modified_ns(const char* path) {
  struct stat info;
  if (stat(path, &info) != 0) return -1;
  return (long long)info.st_mtim.tv_sec * 1000000000LL + info.st_mtim.tv_nsec;
}

/* NAME from "NAME.obj", "NAME.glb" or "NAME.gltf"; 0 if the file is not a mesh. */
static int mesh_name(const char* file, char* name, size_t size) {
  static const char* extensions[] = {".obj", ".glb", ".gltf"};
  const size_t length = strlen(file);
  for (size_t e = 0; e < sizeof(extensions) / sizeof(extensions[0]); ++e) {
    const size_t extension = strlen(extensions[e]);
    if (length > extension && strcmp(file + length - extension, extensions[e]) == 0 && length - extension < size) {
      memcpy(name, file, length - extension);
      name[length - extension] = '\0';
      return 1;
    }
  }
  return 0;
}

static const char* argument(int argc, char** argv, const char* flag, const char* fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (strcmp(argv[i], flag) == 0) return argv[i + 1];
  }
  return fallback;
}

static int has_flag(int argc, char** argv, const char* flag) {
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], flag) == 0) return 1;
  }
  return 0;
}

/* One pass over the folder: cooks every new or changed mesh. Returns the number of failed cooks. */
static int scan(rigcook_context* context, const char* reference, const char* reference_landmarks, const char* watch,
                const char* out, tracked_mesh* tracked, size_t* tracked_count) {
  DIR* folder = opendir(watch);
  if (folder == NULL) {
    fprintf(stderr, "rigcook-editor-watch: error: %s: cannot open the folder\n", watch);
    return 1;
  }
  int failures = 0;
  struct dirent* entry;
  while ((entry = readdir(folder)) != NULL) {
    char name[256], mesh[PATH_BYTES], landmarks[PATH_BYTES], output[PATH_BYTES];
    if (!mesh_name(entry->d_name, name, sizeof(name))) continue;
    snprintf(mesh, sizeof(mesh), "%s/%s", watch, entry->d_name);
    snprintf(landmarks, sizeof(landmarks), "%s/%s.landmarks.json", watch, name);
    snprintf(output, sizeof(output), "%s/%s.glb", out, name);
    const long long mesh_time = modified_ns(mesh), landmarks_time = modified_ns(landmarks);
    if (mesh_time < 0 || landmarks_time < 0) continue; /* its landmarks have not arrived yet */
    const long long stamp = mesh_time > landmarks_time ? mesh_time : landmarks_time;
    size_t slot = 0;
    while (slot < *tracked_count && strcmp(tracked[slot].name, name) != 0) ++slot;
    if (slot < *tracked_count && tracked[slot].modified_ns == stamp) continue; /* cooked already */
    if (slot == *tracked_count) {
      if (*tracked_count == MAX_TRACKED) continue;
      snprintf(tracked[slot].name, sizeof(tracked[slot].name), "%s", name);
      ++*tracked_count;
    }
    tracked[slot].modified_ns = stamp;
    rigcook_clone_desc clone = RIGCOOK_CLONE_DESC_INIT;
    clone.reference = reference;
    clone.reference_landmarks = reference_landmarks;
    clone.target = mesh;
    clone.target_landmarks = landmarks;
    clone.output = output;
    const rigcook_status status = rigcook_clone(context, &clone);
    if (status == RIGCOOK_OK) {
      printf("rigcook-editor-watch: cooked %s -> %s\n", mesh, output);
    } else {
      ++failures;
      printf("rigcook-editor-watch: failed %s (status %d): %s\n", mesh, (int)status, rigcook_last_error(context));
    }
    fflush(stdout);
  }
  closedir(folder);
  return failures;
}

int main(int argc, char** argv) {
  const char* reference = argument(argc, argv, "--reference", NULL);
  const char* reference_landmarks = argument(argc, argv, "--reference-landmarks", NULL);
  const char* watch = argument(argc, argv, "--watch", NULL);
  const char* out = argument(argc, argv, "--out", NULL);
  const char* plugins = argument(argc, argv, "--plugins", NULL);
  const int once = has_flag(argc, argv, "--once");
  const long interval_ms = strtol(argument(argc, argv, "--interval-ms", "500"), NULL, 10);
  if (reference == NULL || watch == NULL || out == NULL || interval_ms <= 0) {
    fprintf(stderr,
            "usage: rigcook-editor-watch --reference REF --watch DIR --out OUT_DIR [--reference-landmarks FILE]\n"
            "                            [--plugins DIR] [--once] [--interval-ms N]\n");
    return 2;
  }
  if (rigcook_api_version() != RIGCOOK_API_VERSION) {
    fprintf(stderr, "rigcook-editor-watch: error: librigcook has API version %u, this program was built for %u\n",
            rigcook_api_version(), RIGCOOK_API_VERSION);
    return 1;
  }
  rigcook_context_desc desc = RIGCOOK_CONTEXT_DESC_INIT;
  const char* folders[1] = {plugins};
  if (plugins != NULL) {
    desc.plugin_folders = folders;
    desc.plugin_folder_count = 1;
  }
  desc.on_message = print_message;
  rigcook_context* context = NULL;
  if (rigcook_context_create(&desc, &context) != RIGCOOK_OK) {
    fprintf(stderr, "rigcook-editor-watch: error: cannot create a rigcook context\n");
    return 1;
  }
  static tracked_mesh tracked[MAX_TRACKED];
  size_t tracked_count = 0;
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  printf("rigcook-editor-watch: librigcook %s; watching %s, cooking into %s\n", rigcook_version_string(), watch, out);
  int failures = 0;
  do {
    failures += scan(context, reference, reference_landmarks, watch, out, tracked, &tracked_count);
    if (once) break;
    const struct timespec pause = {interval_ms / 1000, (interval_ms % 1000) * 1000000L};
    nanosleep(&pause, NULL);
  } while (!stop_requested);
  rigcook_context_destroy(context);
  return once && failures > 0 ? 1 : 0;
}
