// Draws a runtime Crowd with OpenGL 3.3 core: one vertex buffer holding every
// instance's skinned vertices (16 bytes each: position and a packed
// GL_INT_2_10_10_10_REV normal), re-uploaded each frame, one index buffer
// holding every character's triangles, and one draw call per instance with its
// base vertex. A ground plane with a checker pattern, a sun and a sky light.
// Headless, it renders into its own framebuffer object and reads pixels back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rigcook/gl/gl_util.h"
#include "rigcook/gl/png_image.h"
#include "rigcook/runtime/crowd.h"

namespace rigcook::sample {

struct Camera {
  float eye[3] = {0, 2, 8};
  float target[3] = {0, 1, 0};
  float vertical_fov_degrees = 40;
};

class CrowdRenderer {
 public:
  // Needs a current 3.3 core context. `offscreen_width/height` > 0 makes it
  // render into a framebuffer of that size (headless).
  bool Initialize(const runtime::Crowd& crowd, int offscreen_width, int offscreen_height, std::string* error);
  ~CrowdRenderer();

  // Uploads the crowd's skinned vertices and draws them, with per-instance tints.
  void Draw(const runtime::Crowd& crowd, const Camera& camera, int width, int height, bool characters = true);
  // Headless: the last frame, top row first, into `image` (sized once).
  void ReadPixels(gl::Image* image) const;

 private:
  unsigned program_ = 0, ground_program_ = 0;
  unsigned vertex_array_ = 0, vertex_buffer_ = 0, index_buffer_ = 0;
  unsigned ground_array_ = 0, ground_buffer_ = 0;
  gl::OffscreenTarget offscreen_;  // headless only
  int view_projection_location_ = -1, color_location_ = -1;
  int ground_view_projection_location_ = -1;
  std::vector<uint32_t> index_offsets_, index_counts_;  // per character
  std::vector<float> tints_;                            // per instance, rgb
  size_t vertex_bytes_ = 0;
};

}  // namespace rigcook::sample
