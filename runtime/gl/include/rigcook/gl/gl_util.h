// rigcook/gl/gl_util.h: what every renderer of cooked characters needs around
// OpenGL 3.3 core: programs from source, an offscreen framebuffer read back
// top row first, and the camera matrix. Needs a current context.
#pragma once

#include <string>

#include "rigcook/gl/png_image.h"

namespace rigcook::gl {

// Compiles and links a vertex and a fragment shader; 0 with *error (the
// driver's log) on failure.
unsigned LinkProgram(const char* vertex_source, const char* fragment_source, std::string* error);

// An RGBA8 colour and 24-bit depth framebuffer of a fixed size.
class OffscreenTarget {
 public:
  OffscreenTarget() = default;
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  // False, with *error, when the framebuffer is incomplete.
  bool Create(int width, int height, std::string* error);
  bool created() const { return framebuffer_ != 0; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Binds it for drawing and sets the viewport to it.
  void Bind() const;
  // The pixels, top row first, into *image (sized on first use).
  void Read(Image* image) const;

 private:
  unsigned framebuffer_ = 0, colour_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

// Column-major perspective * look-at, Y up: the camera at `eye` looking at
// `target`.
void LookAtPerspective(const float eye[3], const float target[3], float vertical_fov_radians, float aspect,
                       float near_m, float far_m, float view_projection[16]);

}  // namespace rigcook::gl
