#include "rigcook/gl/gl_util.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

namespace rigcook::gl {
namespace {

unsigned Compile(unsigned kind, const char* source, std::string* error) {
  const unsigned shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  int ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {0};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    *error = std::string("shader: ") + log;
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

}  // namespace

unsigned LinkProgram(const char* vertex_source, const char* fragment_source, std::string* error) {
  const unsigned vertex = Compile(GL_VERTEX_SHADER, vertex_source, error);
  const unsigned fragment = vertex ? Compile(GL_FRAGMENT_SHADER, fragment_source, error) : 0;
  if (!fragment) {
    if (vertex) glDeleteShader(vertex);
    return 0;
  }
  const unsigned program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  int ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = {0};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    *error = std::string("program: ") + log;
    glDeleteProgram(program);
    return 0;
  }
  return program;
}

OffscreenTarget::~OffscreenTarget() {
  if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
  const unsigned renderbuffers[] = {colour_, depth_};
  if (colour_ || depth_) glDeleteRenderbuffers(2, renderbuffers);
}

bool OffscreenTarget::Create(int width, int height, std::string* error) {
  width_ = width;
  height_ = height;
  glGenRenderbuffers(1, &colour_);
  glBindRenderbuffer(GL_RENDERBUFFER, colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    *error = "OpenGL: the offscreen framebuffer is incomplete";
    return false;
  }
  return true;
}

void OffscreenTarget::Bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_, height_);
}

void OffscreenTarget::Read(Image* image) const {
  image->width = width_;
  image->height = height_;
  image->rgba.resize(static_cast<size_t>(width_) * height_ * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image->rgba.data());
  // OpenGL's rows run bottom-up.
  const size_t stride = static_cast<size_t>(width_) * 4;
  auto row = [&](int y) { return image->rgba.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(y) * stride); };
  for (int y = 0; y < height_ / 2; ++y) std::swap_ranges(row(y), row(y + 1), row(height_ - 1 - y));
}

void LookAtPerspective(const float eye[3], const float target[3], float vertical_fov_radians, float aspect,
                       float near_m, float far_m, float view_projection[16]) {
  float f[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
  const float fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (float& v : f) v /= fl;
  float s[3] = {-f[2], 0, f[0]};  // f x (0, 1, 0)
  const float sl = std::sqrt(s[0] * s[0] + s[2] * s[2]);
  for (float& v : s) v /= sl;
  const float u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
  const float view[16] = {s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
                          -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]), -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]),
                          f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2], 1};
  const float g = 1.0f / std::tan(0.5f * vertical_fov_radians);
  const float projection[16] = {g / aspect, 0, 0, 0, 0, g, 0, 0, 0, 0, (far_m + near_m) / (near_m - far_m), -1,
                                0, 0, 2 * far_m * near_m / (near_m - far_m), 0};
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      float sum = 0;
      for (int k = 0; k < 4; ++k) sum += projection[4 * k + r] * view[4 * c + k];
      view_projection[4 * c + r] = sum;
    }
  }
}

}  // namespace rigcook::gl
