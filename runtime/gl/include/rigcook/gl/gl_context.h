// rigcook/gl/gl_context.h: an OpenGL 3.3 core context: a GLFW window when a
// display exists, or a surfaceless EGL context (Mesa's llvmpipe works) for
// headless rendering into a framebuffer object. GL functions come from
// libepoxy either way.
#pragma once

#include <memory>
#include <string>

struct GLFWwindow;

namespace rigcook::gl {

class GlContext {
 public:
  // Headless: no window; the caller renders into its own framebuffer.
  static std::unique_ptr<GlContext> CreateHeadless(std::string* error);
  // A window of the given size with a 3.3 core context.
  static std::unique_ptr<GlContext> CreateWindow(int width, int height, const std::string& title, std::string* error);
  ~GlContext();

  bool headless() const { return window_ == nullptr; }
  // Window mode: false once the user closed the window (or pressed Escape).
  bool KeepRunning();
  // Window mode: presents the frame. Headless: waits for rendering to finish.
  void Present();
  void FramebufferSize(int* width, int* height) const;
  std::string Describe() const;  // renderer and version

 private:
  GlContext() = default;
  GLFWwindow* window_ = nullptr;
  void* egl_display_ = nullptr;
  void* egl_context_ = nullptr;
};

}  // namespace rigcook::gl
