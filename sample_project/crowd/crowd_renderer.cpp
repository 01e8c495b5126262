#include "crowd_renderer.h"

#include <epoxy/gl.h>

#include <cmath>
#include <cstring>

namespace rigcook::sample {
namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 normal;
uniform mat4 view_projection;
out vec3 surface_normal;
void main() {
  surface_normal = normal.xyz;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 surface_normal;
uniform vec3 color;
out vec4 fragment;
void main() {
  vec3 n = normalize(surface_normal);
  vec3 sun = normalize(vec3(0.4, 0.8, 0.45));
  float diffuse = max(dot(n, sun), 0.0);
  float sky = 0.55 + 0.45 * n.y;
  vec3 lit = color * (0.35 * sky + 0.8 * diffuse);
  fragment = vec4(pow(lit, vec3(1.0 / 2.2)), 1.0);
}
)";

const char* kGroundVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view_projection;
out vec2 ground;
void main() {
  ground = position.xz;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";

const char* kGroundFragmentShader = R"(#version 330 core
in vec2 ground;
out vec4 fragment;
void main() {
  vec2 cell = floor(ground);
  float checker = mod(cell.x + cell.y, 2.0);
  vec3 color = mix(vec3(0.30, 0.33, 0.36), vec3(0.38, 0.41, 0.44), checker);
  fragment = vec4(pow(color, vec3(1.0 / 2.2)), 1.0);
}
)";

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

unsigned Link(const char* vertex_source, const char* fragment_source, std::string* error) {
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

// Column-major perspective * look-at.
void ViewProjection(const Camera& camera, float aspect, float out[16]) {
  const float* e = camera.eye;
  const float* t = camera.target;
  float f[3] = {t[0] - e[0], t[1] - e[1], t[2] - e[2]};
  const float fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (float& v : f) v /= fl;
  float s[3] = {f[1] * 0 - f[2] * 1, f[2] * 0 - f[0] * 0, f[0] * 1 - f[1] * 0};  // f x up(0,1,0)
  const float sl = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (float& v : s) v /= sl;
  const float u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
  const float view[16] = {s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
                          -(s[0] * e[0] + s[1] * e[1] + s[2] * e[2]), -(u[0] * e[0] + u[1] * e[1] + u[2] * e[2]),
                          f[0] * e[0] + f[1] * e[1] + f[2] * e[2], 1};
  const float near_m = 0.1f, far_m = 200.0f;
  const float g = 1.0f / std::tan(camera.vertical_fov_degrees * 3.14159265f / 360.0f);
  const float projection[16] = {g / aspect, 0, 0, 0, 0, g, 0, 0, 0, 0, (far_m + near_m) / (near_m - far_m), -1,
                                0, 0, 2 * far_m * near_m / (near_m - far_m), 0};
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      float sum = 0;
      for (int k = 0; k < 4; ++k) sum += projection[4 * k + r] * view[4 * c + k];
      out[4 * c + r] = sum;
    }
  }
}

}  // namespace

bool CrowdRenderer::Initialize(const runtime::Crowd& crowd, int offscreen_width, int offscreen_height, std::string* error) {
  program_ = Link(kVertexShader, kFragmentShader, error);
  ground_program_ = program_ ? Link(kGroundVertexShader, kGroundFragmentShader, error) : 0;
  if (!program_ || !ground_program_) return false;
  view_projection_location_ = glGetUniformLocation(program_, "view_projection");
  color_location_ = glGetUniformLocation(program_, "color");
  ground_view_projection_location_ = glGetUniformLocation(ground_program_, "view_projection");

  // Every character's indices, once, in the order the crowd first uses them.
  std::vector<uint32_t> indices;
  std::vector<const runtime::Character*> seen;
  index_offsets_.assign(static_cast<size_t>(crowd.instance_count()), 0);
  index_counts_.assign(static_cast<size_t>(crowd.instance_count()), 0);
  std::vector<uint32_t> character_offset, character_count;
  for (int i = 0; i < crowd.instance_count(); ++i) {
    const runtime::Character* character = &crowd.character_of(i);
    size_t slot = 0;
    while (slot < seen.size() && seen[slot] != character) ++slot;
    if (slot == seen.size()) {
      seen.push_back(character);
      character_offset.push_back(static_cast<uint32_t>(indices.size()));
      character_count.push_back(static_cast<uint32_t>(character->mesh.indices().size()));
      indices.insert(indices.end(), character->mesh.indices().begin(), character->mesh.indices().end());
    }
    index_offsets_[static_cast<size_t>(i)] = character_offset[slot];
    index_counts_[static_cast<size_t>(i)] = character_count[slot];
  }
  // Tints: each instance's material colour shifted a little, deterministically.
  tints_.resize(3 * static_cast<size_t>(crowd.instance_count()));
  for (int i = 0; i < crowd.instance_count(); ++i) {
    const auto& parts = crowd.character_of(i).mesh.parts();
    const float* base = parts.empty() ? nullptr : parts[0].base_color;
    const float hue = 0.61803398875f * static_cast<float>(i);
    for (int c = 0; c < 3; ++c) {
      const float wave = 0.5f + 0.5f * std::cos(6.2831853f * (hue - std::floor(hue) + static_cast<float>(c) / 3.0f));
      tints_[3 * static_cast<size_t>(i) + static_cast<size_t>(c)] = (base ? 0.5f * base[c] : 0.4f) + 0.45f * wave;
    }
  }

  vertex_bytes_ = crowd.total_vertices() * sizeof(runtime::SkinnedVertex);
  glGenVertexArrays(1, &vertex_array_);
  glBindVertexArray(vertex_array_);
  glGenBuffers(1, &vertex_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex_bytes_), nullptr, GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(runtime::SkinnedVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_INT_2_10_10_10_REV, GL_TRUE, sizeof(runtime::SkinnedVertex),
                        reinterpret_cast<const void*>(offsetof(runtime::SkinnedVertex, normal)));
  glGenBuffers(1, &index_buffer_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(), GL_STATIC_DRAW);

  const float extent = 200.0f;
  const float ground[] = {-extent, 0, -extent, extent, 0, -extent, extent, 0, extent,
                          -extent, 0, -extent, extent, 0, extent,  -extent, 0, extent};
  glGenVertexArrays(1, &ground_array_);
  glBindVertexArray(ground_array_);
  glGenBuffers(1, &ground_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, ground_buffer_);
  glBufferData(GL_ARRAY_BUFFER, sizeof(ground), ground, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glBindVertexArray(0);

  if (offscreen_width > 0 && offscreen_height > 0) {
    offscreen_width_ = offscreen_width;
    offscreen_height_ = offscreen_height;
    glGenRenderbuffers(1, &color_buffer_);
    glBindRenderbuffer(GL_RENDERBUFFER, color_buffer_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, offscreen_width, offscreen_height);
    glGenRenderbuffers(1, &depth_buffer_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, offscreen_width, offscreen_height);
    glGenFramebuffers(1, &framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_buffer_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_buffer_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      *error = "OpenGL: the offscreen framebuffer is incomplete";
      return false;
    }
  }
  if (glGetError() != GL_NO_ERROR) {
    *error = "OpenGL: an error while creating buffers";
    return false;
  }
  return true;
}

CrowdRenderer::~CrowdRenderer() {
  const unsigned buffers[] = {vertex_buffer_, index_buffer_, ground_buffer_};
  glDeleteBuffers(3, buffers);
  const unsigned arrays[] = {vertex_array_, ground_array_};
  glDeleteVertexArrays(2, arrays);
  if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
  const unsigned renderbuffers[] = {color_buffer_, depth_buffer_};
  glDeleteRenderbuffers(2, renderbuffers);
  if (program_) glDeleteProgram(program_);
  if (ground_program_) glDeleteProgram(ground_program_);
}

void CrowdRenderer::Draw(const runtime::Crowd& crowd, const Camera& camera, int width, int height, bool characters) {
  if (framebuffer_) {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    width = offscreen_width_;
    height = offscreen_height_;
  }
  glViewport(0, 0, width, height);
  glClearColor(0.62f, 0.74f, 0.86f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  float view_projection[16];
  ViewProjection(camera, static_cast<float>(width) / static_cast<float>(height), view_projection);

  glUseProgram(ground_program_);
  glUniformMatrix4fv(ground_view_projection_location_, 1, GL_FALSE, view_projection);
  glBindVertexArray(ground_array_);
  glDisable(GL_CULL_FACE);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glEnable(GL_CULL_FACE);

  if (!characters) return;
  glUseProgram(program_);
  glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, view_projection);
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  if (crowd.instance_count() > 0) {
    // Orphan and refill: the driver need not wait for the previous frame's draws.
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex_bytes_), nullptr, GL_STREAM_DRAW);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(vertex_bytes_), crowd.skinned(0).data());
  }
  for (int i = 0; i < crowd.instance_count(); ++i) {
    const float* tint = &tints_[3 * static_cast<size_t>(i)];
    glUniform3f(color_location_, tint[0], tint[1], tint[2]);
    const size_t base = static_cast<size_t>(crowd.skinned(i).data() - crowd.skinned(0).data());
    glDrawElementsBaseVertex(GL_TRIANGLES, static_cast<GLsizei>(index_counts_[static_cast<size_t>(i)]), GL_UNSIGNED_INT,
                             reinterpret_cast<const void*>(static_cast<uintptr_t>(index_offsets_[static_cast<size_t>(i)]) * sizeof(uint32_t)),
                             static_cast<GLint>(base));
  }
  glBindVertexArray(0);
}

void CrowdRenderer::ReadPixels(gl::Image* image) const {
  image->width = offscreen_width_;
  image->height = offscreen_height_;
  image->rgba.resize(static_cast<size_t>(offscreen_width_) * offscreen_height_ * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, offscreen_width_, offscreen_height_, GL_RGBA, GL_UNSIGNED_BYTE, image->rgba.data());
  // OpenGL's rows run bottom-up.
  const size_t stride = static_cast<size_t>(offscreen_width_) * 4;
  std::vector<uint8_t>& p = image->rgba;
  for (int y = 0; y < offscreen_height_ / 2; ++y) {
    std::swap_ranges(p.begin() + static_cast<std::ptrdiff_t>(y * stride), p.begin() + static_cast<std::ptrdiff_t>((y + 1) * stride),
                     p.begin() + static_cast<std::ptrdiff_t>((offscreen_height_ - 1 - y) * stride));
  }
}

}  // namespace rigcook::sample
