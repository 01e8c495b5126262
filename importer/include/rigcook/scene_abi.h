// rigcook/scene_abi.h: converts between the C++ scene model and the plain-C
// rc_scene that crosses the plugin boundary. Used by the host and by plugins.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rigcook/plugin_abi.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook {

// A read-only rc_scene over a Scene. The Scene must outlive the view and stay
// unchanged while it is in use; the view owns only the small C arrays.
class SceneView {
 public:
  explicit SceneView(const Scene& scene);
  SceneView(const SceneView&) = delete;
  SceneView& operator=(const SceneView&) = delete;

  const rc_scene* get() const { return &view_; }

 private:
  rc_scene view_ = {};
  std::vector<rc_node> nodes_;
  std::vector<rc_mesh> meshes_;
  std::vector<std::vector<rc_primitive>> primitives_;
  std::vector<rc_skin> skins_;
  std::vector<rc_animation> animations_;
  std::vector<std::vector<rc_channel>> channels_;
  std::vector<rc_material> materials_;
  std::vector<rc_json_object> textures_;
  std::vector<rc_json_object> samplers_;
  std::vector<rc_image> images_;
};

// Deep-copies an rc_scene into a Scene. Counts and pointers are checked for
// consistency (a NULL array with a non-zero count is an error); the result is
// not validated beyond that: call Scene::Validate().
StatusOr<Scene> SceneFromView(const rc_scene& view);

// A Scene together with its view, as a plugin hands it to the host.
struct OwnedScene {
  explicit OwnedScene(Scene s) : scene(std::move(s)), view(scene) {}
  Scene scene;
  SceneView view;
};

rc_status_code ToStatusCode(StatusCode code);
StatusCode FromStatusCode(int32_t code);

}  // namespace rigcook
