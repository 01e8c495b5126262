#include "crowd_renderer.h"

#include "rigcook/gl/gl_util.h"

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

}  // namespace

bool CrowdRenderer::Initialize(const runtime::Crowd& crowd, int offscreen_width, int offscreen_height, std::string* error) {
  program_ = gl::LinkProgram(kVertexShader, kFragmentShader, error);
  ground_program_ = program_ ? gl::LinkProgram(kGroundVertexShader, kGroundFragmentShader, error) : 0;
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

  if (offscreen_width > 0 && offscreen_height > 0 && !offscreen_.Create(offscreen_width, offscreen_height, error)) {
    return false;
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
  if (program_) glDeleteProgram(program_);
  if (ground_program_) glDeleteProgram(ground_program_);
}

void CrowdRenderer::Draw(const runtime::Crowd& crowd, const Camera& camera, int width, int height, bool characters) {
  if (offscreen_.created()) {
    offscreen_.Bind();
    width = offscreen_.width();
    height = offscreen_.height();
  } else {
    glViewport(0, 0, width, height);
  }
  glClearColor(0.62f, 0.74f, 0.86f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  float view_projection[16];
  gl::LookAtPerspective(camera.eye, camera.target, camera.vertical_fov_degrees * 3.14159265f / 180.0f,
                        static_cast<float>(width) / static_cast<float>(height), 0.1f, 200.0f, view_projection);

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

void CrowdRenderer::ReadPixels(gl::Image* image) const { offscreen_.Read(image); }

}  // namespace rigcook::sample
