#include "rigcook/gl/gl_context.h"

#include <cstring>

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace rigcook::gl {

std::unique_ptr<GlContext> GlContext::CreateHeadless(std::string* error) {
  // A client extension: asked of EGL_NO_DISPLAY, before any display exists.
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client_extensions == nullptr || std::strstr(client_extensions, "EGL_EXT_platform_base") == nullptr ||
      std::strstr(client_extensions, "EGL_MESA_platform_surfaceless") == nullptr) {
    *error = "EGL: no surfaceless platform (EGL_MESA_platform_surfaceless; install libegl-mesa0)";
    return nullptr;
  }
  EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) {
    *error = "EGL: no surfaceless display (EGL_MESA_platform_surfaceless; install libegl-mesa0)";
    return nullptr;
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    *error = "EGL: eglInitialize failed";
    return nullptr;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(display);
    *error = "EGL: desktop OpenGL is not available";
    return nullptr;
  }
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                      EGL_RED_SIZE,     8,               EGL_GREEN_SIZE,      8,
                                      EGL_BLUE_SIZE,    8,               EGL_DEPTH_SIZE,      24,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, config_attributes, &config, 1, &configs) || configs < 1) config = nullptr;
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT || !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    eglTerminate(display);
    *error = "EGL: cannot make a surfaceless OpenGL 3.3 core context current";
    return nullptr;
  }
  std::unique_ptr<GlContext> gl(new GlContext());
  gl->egl_display_ = display;
  gl->egl_context_ = context;
  return gl;
}

std::unique_ptr<GlContext> GlContext::CreateWindow(int width, int height, const std::string& title, std::string* error) {
  if (!glfwInit()) {
    *error = "GLFW: cannot initialize (no display?); use --headless";
    return nullptr;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  GLFWwindow* window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    glfwTerminate();
    *error = "GLFW: cannot create an OpenGL 3.3 core window; use --headless";
    return nullptr;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  std::unique_ptr<GlContext> gl(new GlContext());
  gl->window_ = window;
  return gl;
}

GlContext::~GlContext() {
  if (window_) {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  if (egl_display_) {
    eglMakeCurrent(egl_display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(egl_display_, egl_context_);
    eglTerminate(egl_display_);
  }
}

bool GlContext::KeepRunning() {
  if (!window_) return true;
  glfwPollEvents();
  if (glfwGetKey(window_, GLFW_KEY_ESCAPE) == GLFW_PRESS) glfwSetWindowShouldClose(window_, GLFW_TRUE);
  return !glfwWindowShouldClose(window_);
}

void GlContext::Present() {
  if (window_) {
    glfwSwapBuffers(window_);
  } else {
    glFinish();
  }
}

void GlContext::FramebufferSize(int* width, int* height) const {
  if (window_) glfwGetFramebufferSize(window_, width, height);
}

std::string GlContext::Describe() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + ", OpenGL " + (version ? version : "?");
}

}  // namespace rigcook::gl
