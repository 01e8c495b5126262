#include "landmark_editor.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "editor_page.h"  // generated: kEditorIndexHtml, kEditorScript
#include "rigcook/file_io.h"

namespace rigcook::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr size_t kMaxBodyBytes = 16u << 20;
constexpr size_t kMaxLandmarkCount = 10000;
constexpr size_t kMaxNameLength = 256;

// three.js's files the page loads (the build copies the same list,
// RIGCOOK_THREEJS_FILES), by URL below the token, and their place under the
// three.js folder (its npm package layout). The URLs follow three.js's own
// import map: build/X is three/X, examples/jsm/X is three/addons/X.
const std::map<std::string, std::string>& ThreeFiles() {
  static const std::map<std::string, std::string> files = [] {
    std::map<std::string, std::string> map;
    std::stringstream list(RIGCOOK_THREEJS_FILES);
    for (std::string file; std::getline(list, file, ',');) {
      const std::string build = "build/", addons = "examples/jsm/";
      if (file.rfind(build, 0) == 0) map["three/" + file.substr(build.size())] = file;
      if (file.rfind(addons, 0) == 0) map["three/addons/" + file.substr(addons.size())] = file;
    }
    return map;
  }();
  return files;
}

// 128 random bits as hex, for the session's path.
StatusOr<std::string> RandomToken() {
  unsigned char bytes[16];
  const int fd = open("/dev/urandom", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return IoError("/dev/urandom", "cannot open it for the session token");
  const ssize_t got = read(fd, bytes, sizeof(bytes));
  close(fd);
  if (got != static_cast<ssize_t>(sizeof(bytes))) return IoError("/dev/urandom", "short read");
  static const char* hex = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes) token += hex[b >> 4], token += hex[b & 15];
  return token;
}

// One character as the page sees it: its surface, frame and landmarks.
struct Character {
  std::string path;
  std::vector<uint8_t> surface;  // float32 positions, uint32 triangles
  json info;                     // export_surface's
  json landmarks = json::object({{"landmarks", json::array()}, {"cuts", json::array()}});
  std::string source_note;
};

// The character's surface for the page; with landmarks_out, also its
// automatic landmarks (like: the scene and landmarks file they are placed
// like, as rigcook landmarks --like), from the same shape analysis. Their
// failure is the info's landmarks_error.
Status ExportSurface(PluginRegistry& registry, const Scene& scene, const std::string& folder, const std::string& stem,
                     const std::string& landmarks_out, const Scene* like, const std::string& like_landmarks,
                     Reporter& reporter, Character* character) {
  RIGCOOK_ASSIGN_OR_RETURN(LoadedPlugin * processor, registry.Processor("rig_clone"));
  const std::string surface = folder + "/" + stem + ".surface", info = folder + "/" + stem + ".json";
  Options options = {{"operation", "export_surface"}, {"surface_out", surface}, {"surface_info_out", info}};
  std::vector<const Scene*> scenes = {&scene};
  if (!landmarks_out.empty()) {
    options["landmarks_out"] = landmarks_out;
    if (!like_landmarks.empty()) options["like_landmarks"] = like_landmarks;
    if (like != nullptr) scenes.push_back(like);
  }
  RIGCOOK_RETURN_IF_ERROR(CallProcess(*processor, scenes, options, reporter).status());
  RIGCOOK_ASSIGN_OR_RETURN(character->surface, ReadFileBytes(surface));
  RIGCOOK_ASSIGN_OR_RETURN(const std::vector<uint8_t> text, ReadFileBytes(info));
  character->info = json::parse(text.begin(), text.end());
  character->path = scene.source.path;
  return Status::Ok();
}

// A landmarks file's JSON, or nullopt (with the reason) when it is not one.
std::optional<json> ReadLandmarksJson(const std::string& path, std::string* error) {
  StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(path, kMaxBodyBytes);
  if (!bytes.ok()) {
    *error = bytes.status().message();
    return std::nullopt;
  }
  json parsed = json::parse(bytes->begin(), bytes->end(), nullptr, false);
  if (!parsed.is_object() || !parsed.contains("landmarks") || !parsed["landmarks"].is_array()) {
    *error = path + ": not a landmarks file";
    return std::nullopt;
  }
  if (!parsed.contains("cuts")) parsed["cuts"] = json::array();
  return parsed;
}

// The landmarks a page sends, checked (names unique and short, positions
// finite, loops of three or more placed names) and written back in order.
std::optional<json> CheckedLandmarks(const json& body, std::string* error) {
  if (!body.is_object() || !body.contains("landmarks") || !body["landmarks"].is_array()) {
    *error = "the request holds no landmarks array";
    return std::nullopt;
  }
  if (body["landmarks"].size() > kMaxLandmarkCount) {
    *error = "too many landmarks";
    return std::nullopt;
  }
  json out = {{"landmarks", json::array()}, {"cuts", json::array()}};
  std::set<std::string> names;
  for (const json& landmark : body["landmarks"]) {
    if (!landmark.is_object() || !landmark.contains("name") || !landmark["name"].is_string() ||
        !landmark.contains("position") || !landmark["position"].is_array() || landmark["position"].size() != 3) {
      *error = "a landmark is not {\"name\", \"position\": [x, y, z]}";
      return std::nullopt;
    }
    const std::string name = landmark["name"].get<std::string>();
    if (name.empty() || name.size() > kMaxNameLength) {
      *error = "a landmark name is empty or longer than 256 characters";
      return std::nullopt;
    }
    if (!names.insert(name).second) {
      *error = "landmark " + name + " is named twice";
      return std::nullopt;
    }
    json position = json::array();
    for (const json& x : landmark["position"]) {
      if (!x.is_number() || !std::isfinite(x.get<double>())) {
        *error = "landmark " + name + ": its position is not three finite numbers";
        return std::nullopt;
      }
      position.push_back(x.get<double>());
    }
    out["landmarks"].push_back({{"name", name}, {"position", position}});
  }
  if (body.contains("cuts")) {
    if (!body["cuts"].is_array()) {
      *error = "cuts is not an array of loops";
      return std::nullopt;
    }
    for (size_t l = 0; l < body["cuts"].size(); ++l) {
      const json& loop = body["cuts"][l];
      if (!loop.is_array() || loop.size() < 3) {
        *error = "loop " + std::to_string(l + 1) + " has fewer than three landmarks";
        return std::nullopt;
      }
      for (const json& name : loop) {
        if (!name.is_string() || !names.count(name.get<std::string>())) {
          *error = "loop " + std::to_string(l + 1) + " names " + (name.is_string() ? name.get<std::string>() : "a non-name") +
                   ", which is not placed";
          return std::nullopt;
        }
      }
      out["cuts"].push_back(loop);
    }
  }
  return out;
}

std::string LandmarksText(const json& landmarks) {
  // One landmark per line, as rigcook landmarks writes them.
  std::string text = "{\n  \"landmarks\": [\n";
  for (size_t i = 0; i < landmarks["landmarks"].size(); ++i) {
    text += "    " + landmarks["landmarks"][i].dump() + (i + 1 < landmarks["landmarks"].size() ? ",\n" : "\n");
  }
  text += "  ],\n  \"cuts\": " + landmarks["cuts"].dump() + "\n}\n";
  return text;
}

json JsonError(const std::string& message) { return {{"ok", false}, {"error", message}}; }

// Starts xdg-open on the URL, detached: an intermediate child forks it and
// exits at once, so nothing is left to reap (SIGCHLD keeps its default: the
// Assimp reader waits for its own helper processes).
void OpenBrowser(const std::string& url) {
  const pid_t child = fork();
  if (child < 0) return;
  if (child == 0) {
    if (fork() == 0) {
      const int null = open("/dev/null", O_RDWR);
      if (null >= 0) dup2(null, STDOUT_FILENO), dup2(null, STDERR_FILENO);
      execlp("xdg-open", "xdg-open", url.c_str(), static_cast<char*>(nullptr));
    }
    _exit(0);
  }
  waitpid(child, nullptr, 0);
}

}  // namespace

int RunLandmarkEditor(PluginRegistry& registry, const EditorOptions& options, Reporter& reporter) {
  auto fail = [](const Status& status) {
    std::fprintf(stderr, "rigcook: error: %s\n", status.message().c_str());
    return 1;
  };
  std::error_code code;
  if (!fs::exists(options.mesh, code)) return fail(NotFound(options.mesh, "no such file"));
  for (const auto& [url, file] : ThreeFiles()) {
    if (!fs::exists(fs::path(options.three_dir) / file, code)) {
      return fail(NotFound((fs::path(options.three_dir) / file).string(),
                           "three.js is not installed beside rigcook (scripts/setup.sh installs it, the build copies it)"));
    }
  }
  char folder_template[] = "/tmp/rigcook-editor-XXXXXX";
  if (mkdtemp(folder_template) == nullptr) return fail(IoError("/tmp", "cannot make the editor's temporary folder"));
  const std::string folder = folder_template;
  struct Cleanup {
    std::string folder;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(folder, ignored);
    }
  } cleanup{folder};

  // Each character is read once: the mesh, and --like's asset (or the one
  // beside --like's landmarks file).
  StatusOr<LikeInputs> like = ResolveLike(registry, options.like);
  if (!like.ok()) return fail(like.status());
  StatusOr<Scene> mesh_scene = ReadScene(registry, options.mesh, options.reader_options, reporter);
  if (!mesh_scene.ok()) return fail(mesh_scene.status());
  std::optional<Scene> other_scene;
  if (!like->asset.empty()) {
    StatusOr<Scene> read = ReadScene(registry, like->asset, options.reader_options, reporter);
    if (!read.ok()) return fail(read.status());
    other_scene = std::move(*read);
  }
  // The mesh and its landmarks: the file beside it, else placed automatically.
  Character mesh;
  const std::string save_path = DefaultLandmarksPath(options.mesh);
  const bool saved_before = fs::exists(save_path, code);
  const std::string automatic = saved_before ? std::string() : folder + "/automatic.landmarks.json";
  Status status = ExportSurface(registry, *mesh_scene, folder, "mesh", automatic, other_scene ? &*other_scene : nullptr,
                                like->landmarks, reporter, &mesh);
  if (!status.ok()) return fail(status);
  std::string error;
  if (saved_before) {
    std::optional<json> file = ReadLandmarksJson(save_path, &error);
    if (!file) return fail(InvalidInput(save_path, "landmarks", error));
    mesh.landmarks = *file;
    mesh.source_note = "landmarks from " + save_path;
  } else if (!mesh.info.contains("landmarks_error")) {
    std::optional<json> file = ReadLandmarksJson(automatic, &error);
    if (file) mesh.landmarks = *file;
    mesh.source_note = "automatic landmarks: check them, drag any that is off, then save";
  } else {
    mesh.source_note = "no automatic landmarks (" + mesh.info["landmarks_error"].get<std::string>() + "): click to place them";
  }
  // The other character and its landmarks: --like's file, the file beside
  // its asset, else placed automatically.
  std::optional<Character> other;
  std::string other_landmarks = like->landmarks;
  if (other_scene) {
    other.emplace();
    const std::string other_automatic = other_landmarks.empty() ? folder + "/other.landmarks.json" : std::string();
    status = ExportSurface(registry, *other_scene, folder, "other", other_automatic, nullptr, "", reporter, &*other);
    if (!status.ok()) return fail(status);
    if (!other_automatic.empty() && !other->info.contains("landmarks_error")) other_landmarks = other_automatic;
  }
  json names = json::array();
  if (!other_landmarks.empty()) {
    std::optional<json> file = ReadLandmarksJson(other_landmarks, &error);
    if (!file) return fail(InvalidInput(other_landmarks, "landmarks", error));
    if (other) other->landmarks = *file;
    for (const json& landmark : (*file)["landmarks"]) names.push_back(landmark["name"]);
  }
  if (names.empty()) {
    for (const json& landmark : mesh.landmarks["landmarks"]) names.push_back(landmark["name"]);
  }
  if (names.empty()) names = mesh.info["standard_names"];
  const bool can_preview = other && other->info["rigged"].get<bool>() && !mesh.info["rigged"].get<bool>();

  StatusOr<std::string> token = RandomToken();
  if (!token.ok()) return fail(token.status());
  const std::string prefix = "/" + *token + "/";

  httplib::Server server;
  std::mutex work;  // plugins run one request at a time
  int preview_count = 0;
  int port = options.port;
  server.set_payload_max_length(kMaxBodyBytes);
  server.set_pre_routing_handler([&](const httplib::Request& request, httplib::Response& response) {
    const std::string host = request.get_header_value("Host");
    const std::string here = std::to_string(port);
    const bool local_host = host == "127.0.0.1:" + here || host == "localhost:" + here;
    const std::string origin = request.get_header_value("Origin");
    const bool same_origin = origin.empty() || origin == "http://127.0.0.1:" + here || origin == "http://localhost:" + here;
    if (!local_host || !same_origin || request.path.compare(0, prefix.size(), prefix) != 0) {
      response.status = 403;
      response.set_content("forbidden\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  auto route = [&](const std::string& path) { return prefix + path; };
  server.Get(route(""), [&](const httplib::Request&, httplib::Response& response) {
    response.set_content(kEditorIndexHtml, "text/html; charset=utf-8");
  });
  server.Get(route("editor.js"), [&](const httplib::Request&, httplib::Response& response) {
    response.set_content(kEditorScript, "text/javascript");
  });
  for (const auto& [url, file] : ThreeFiles()) {
    const std::string path = (fs::path(options.three_dir) / file).string();
    server.Get(route(url), [path](const httplib::Request&, httplib::Response& response) {
      StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(path);
      if (!bytes.ok()) {
        response.status = 404;
        return;
      }
      response.set_content(reinterpret_cast<const char*>(bytes->data()), bytes->size(), "text/javascript");
    });
  }
  server.Get(route("api/state"), [&](const httplib::Request&, httplib::Response& response) {
    json state = {{"mesh",
                   {{"path", mesh.path},
                    {"save_path", save_path},
                    {"vertex_count", mesh.info["vertex_count"]},
                    {"triangle_count", mesh.info["triangle_count"]},
                    {"height", mesh.info["height"]}}},
                  {"frame", mesh.info["frame"]},
                  {"names", names},
                  {"landmarks", mesh.landmarks["landmarks"]},
                  {"cuts", mesh.landmarks["cuts"]},
                  {"source_note", mesh.source_note},
                  {"preview", can_preview},
                  {"preview_unavailable", "a preview needs --like a rigged character to clone from"},
                  {"other", nullptr}};
    if (other) {
      state["other"] = {{"path", other->path},
                        {"vertex_count", other->info["vertex_count"]},
                        {"triangle_count", other->info["triangle_count"]},
                        {"height", other->info["height"]},
                        {"frame", other->info["frame"]},
                        {"landmarks", other->landmarks["landmarks"]},
                        {"cuts", other->landmarks["cuts"]}};
    }
    response.set_content(state.dump(), "application/json");
  });
  auto serve_surface = [](const Character& character) {
    return [&character](const httplib::Request&, httplib::Response& response) {
      response.set_content(reinterpret_cast<const char*>(character.surface.data()), character.surface.size(),
                           "application/octet-stream");
    };
  };
  server.Get(route("api/mesh.bin"), serve_surface(mesh));
  if (other) server.Get(route("api/other.bin"), serve_surface(*other));
  server.Post(route("api/save"), [&](const httplib::Request& request, httplib::Response& response) {
    std::string why;
    const std::optional<json> landmarks = CheckedLandmarks(json::parse(request.body, nullptr, false), &why);
    if (!landmarks) {
      response.status = 400;
      response.set_content(JsonError(why).dump(), "application/json");
      return;
    }
    const std::string text = LandmarksText(*landmarks);
    const Status written = WriteFileAtomically(save_path, text.data(), text.size());
    if (!written.ok()) {
      response.status = 500;
      response.set_content(JsonError(written.message()).dump(), "application/json");
      return;
    }
    std::fprintf(stderr, "landmarks edit: saved %zu landmarks to %s\n", (*landmarks)["landmarks"].size(), save_path.c_str());
    response.set_content(json({{"ok", true}, {"path", save_path}}).dump(), "application/json");
  });
  server.Post(route("api/preview"), [&](const httplib::Request& request, httplib::Response& response) {
    std::string why;
    const std::optional<json> landmarks = CheckedLandmarks(json::parse(request.body, nullptr, false), &why);
    if (!can_preview || !landmarks) {
      response.status = 400;
      response.set_content(JsonError(!can_preview ? "a preview needs --like a rigged character" : why).dump(), "application/json");
      return;
    }
    std::lock_guard<std::mutex> lock(work);
    const std::string target_landmarks = folder + "/preview.target.landmarks.json";
    const std::string reference_landmarks = folder + "/preview.reference.landmarks.json";
    // Both sides cut along the loops being edited.
    json reference_set = other->landmarks;
    reference_set["cuts"] = (*landmarks)["cuts"];
    const std::string target_text = LandmarksText(*landmarks), reference_text = LandmarksText(reference_set);
    Status done = WriteFileBytes(target_landmarks, target_text.data(), target_text.size());
    if (done.ok()) done = WriteFileBytes(reference_landmarks, reference_text.data(), reference_text.size());
    CloneRequest clone;
    clone.reference = other->path;
    clone.target = options.mesh;
    clone.reference_landmarks = reference_landmarks;
    clone.target_landmarks = target_landmarks;
    clone.output = folder + "/preview-" + std::to_string(++preview_count) + ".glb";
    clone.writer_options = {{"compression", "none"}};
    clone.reader_options = options.reader_options;
    Reporter quiet;
    if (done.ok()) done = CloneScenes(registry, *other_scene, *mesh_scene, clone, quiet);
    if (!done.ok()) {
      response.status = 422;
      response.set_content(JsonError(done.message()).dump(), "application/json");
      return;
    }
    response.set_content(json({{"ok", true}, {"url", "./api/preview.glb?n=" + std::to_string(preview_count)}}).dump(),
                         "application/json");
  });
  server.Get(route("api/preview.glb"), [&](const httplib::Request&, httplib::Response& response) {
    std::lock_guard<std::mutex> lock(work);
    StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(folder + "/preview-" + std::to_string(preview_count) + ".glb");
    if (!bytes.ok()) {
      response.status = 404;
      return;
    }
    response.set_content(reinterpret_cast<const char*>(bytes->data()), bytes->size(), "model/gltf-binary");
  });

  if (port == 0) {
    port = server.bind_to_any_port("127.0.0.1");
  } else if (!server.bind_to_port("127.0.0.1", port)) {
    port = -1;
  }
  if (port < 0) return fail(IoError("127.0.0.1:" + std::to_string(options.port), "cannot listen there (in use?)"));
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + prefix;
  std::printf("%s\n", url.c_str());
  std::fflush(stdout);
  std::fprintf(stderr, "landmarks edit: editing %s (saving to %s); Ctrl-C stops\n", options.mesh.c_str(), save_path.c_str());

  // Signals are taken by this thread alone: the server's threads start with them blocked.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::thread serving([&] { server.listen_after_bind(); });
  if (options.open) OpenBrowser(url);
  int received = 0;
  sigwait(&stop_signals, &received);
  server.stop();
  serving.join();
  std::fprintf(stderr, "landmarks edit: stopped\n");
  return 0;
}

}  // namespace rigcook::cli
