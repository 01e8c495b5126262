#include "preview.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "rigcook/gl/gl_context.h"
#include "rigcook/gl/gl_util.h"
#include "rigcook/gl/png_image.h"
#include "rigcook/runtime/runtime.h"

namespace rigcook::cli {
namespace {

namespace rt = rigcook::runtime;

const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 normal;
layout(location = 2) in vec3 color;
uniform mat4 view_projection;
out vec3 surface_normal;
out vec3 surface_color;
void main() {
  surface_normal = normal.xyz;
  surface_color = color;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";

const char* kMeshFragment = R"(#version 330 core
in vec3 surface_normal;
in vec3 surface_color;
uniform float translucency;
out vec4 fragment;
void main() {
  vec3 n = normalize(surface_normal);
  float diffuse = max(dot(n, normalize(vec3(0.3, 0.6, 0.75))), 0.0);
  vec3 lit = surface_color * (0.35 + 0.75 * diffuse);
  fragment = vec4(pow(lit, vec3(1.0 / 2.2)), 1.0 - translucency);
}
)";

const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view_projection;
void main() {
  gl_Position = view_projection * vec4(position, 1.0);
  gl_PointSize = 6.0;
}
)";

const char* kLineFragment = R"(#version 330 core
uniform vec3 color;
out vec4 fragment;
void main() { fragment = vec4(color, 1.0); }
)";

// The camera matrix that frames the box from its front.
void Camera(const rt::Float3& low, const rt::Float3& high, float aspect, float out[16]) {
  const float centre[3] = {0.5f * (low.x + high.x), 0.5f * (low.y + high.y), 0.5f * (low.z + high.z)};
  const float width_x = high.x - low.x, width_z = high.z - low.z, height = high.y - low.y;
  // Face the character: look along the box's thinner horizontal axis.
  const bool along_z = width_z <= width_x;
  const float across = along_z ? width_x : width_z;
  const float depth = along_z ? width_z : width_x;
  const float fov = 30.0f * 3.14159265f / 180.0f;
  const float fit = std::max(height, across / aspect);
  const float distance = 0.5f * depth + 0.6f * fit / std::tan(0.5f * fov);
  const float eye[3] = {centre[0] + (along_z ? 0.0f : distance), centre[1] + 0.15f * height,
                        centre[2] + (along_z ? distance : 0.0f)};
  gl::LookAtPerspective(eye, centre, fov, aspect, 0.01f * distance, 10.0f * distance, out);
}

// A distinct colour per joint (golden-ratio hues), darker for smaller weights.
void JointColour(int joint, float weight, float out[3]) {
  const float hue = std::fmod(0.61803398875f * static_cast<float>(joint) + 0.1f, 1.0f) * 6.0f;
  const float x = 1.0f - std::fabs(std::fmod(hue, 2.0f) - 1.0f);
  float rgb[3] = {0, 0, 0};
  const int sector = static_cast<int>(hue);
  const float table[6][3] = {{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}};
  std::copy(table[std::min(sector, 5)], table[std::min(sector, 5)] + 3, rgb);
  const float value = 0.3f + 0.7f * weight;
  for (int c = 0; c < 3; ++c) out[c] = value * (0.25f + 0.75f * rgb[c]);
}

// The skinned mesh, joint model matrices and palette at a time of a clip
// (clip < 0: the rest pose).
struct Posed {
  std::vector<rt::SkinnedVertex> vertices;
  std::vector<rt::Float4x4> models;
};

bool Pose(const rt::Character& character, int clip, float time_s, Posed* posed) {
  const size_t joints = static_cast<size_t>(character.skeleton.joint_count());
  std::vector<rt::Transform> locals(character.skeleton.rest_pose().begin(), character.skeleton.rest_pose().end());
  if (clip >= 0) {
    const rt::Animation& animation = character.animations[static_cast<size_t>(clip)];
    std::vector<uint32_t> cursors(animation.tracks().size(), 0);
    rt::SamplingJob sampling{&animation, character.skeleton.rest_pose(), {cursors}, time_s, locals};
    if (!sampling.Run()) return false;
  }
  posed->models.resize(joints);
  rt::LocalToModelJob local_to_model;
  local_to_model.skeleton = &character.skeleton;
  local_to_model.locals = locals;
  local_to_model.models = posed->models;
  std::vector<rt::Float4x4> palette(joints);
  rt::SkinningPaletteJob palette_job{posed->models, character.mesh.inverse_bind_matrices(), palette};
  posed->vertices.resize(character.mesh.vertices().size());
  rt::SkinningJob skinning{palette, character.mesh.vertices(), posed->vertices, rt::SkinningPath::kAuto};
  return local_to_model.Run() && palette_job.Run() && skinning.Run();
}

}  // namespace

std::string RenderPreview(const std::string& glb, const std::string& png, const PreviewOptions& options) {
  rt::Character character;
  const rt::LoadResult loaded = rt::LoadCharacterFile(glb, &character);
  if (!loaded.ok()) return loaded.message;
  std::string error;
  std::unique_ptr<gl::GlContext> context = gl::GlContext::CreateHeadless(&error);
  if (!context) return error;
  const int width = options.panel_width, height = options.panel_height;
  const int frames = character.animations.empty() ? 0 : std::max(0, options.frames);
  const int panels = 2 + frames;

  const unsigned mesh_program = gl::LinkProgram(kMeshVertex, kMeshFragment, &error);
  const unsigned line_program = mesh_program ? gl::LinkProgram(kLineVertex, kLineFragment, &error) : 0;
  if (!mesh_program || !line_program) return "OpenGL: the preview shaders do not build: " + error;
  gl::OffscreenTarget target;
  if (!target.Create(width, height, &error)) return error;
  unsigned array = 0, buffers[4] = {0, 0, 0, 0};
  glGenVertexArrays(1, &array);
  glBindVertexArray(array);
  glGenBuffers(4, buffers);  // skinned vertices, colours, indices, skeleton lines
  const rt::SkinnedMesh& mesh = character.mesh;
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices().size() * sizeof(uint32_t)), mesh.indices().data(),
               GL_STATIC_DRAW);

  // Colours: neutral grey, and the strongest joint of each vertex.
  const size_t vertex_count = mesh.vertices().size();
  std::vector<float> grey(3 * vertex_count, 0.72f), heat(3 * vertex_count);
  for (size_t v = 0; v < vertex_count; ++v) {
    const rt::SkinVertex& vertex = mesh.vertices()[v];
    int strongest = 0;
    for (int k = 1; k < 4; ++k) {
      if (vertex.weights[k] > vertex.weights[strongest]) strongest = k;
    }
    JointColour(vertex.joints[strongest], vertex.weights[strongest] / 65535.0f, &heat[3 * v]);
  }

  Posed rest;
  if (!Pose(character, -1, 0, &rest)) return "the rest pose does not evaluate";
  rt::Float3 low = {1e30f, 1e30f, 1e30f}, high = {-1e30f, -1e30f, -1e30f};
  for (const rt::SkinnedVertex& v : rest.vertices) {
    low = {std::min(low.x, v.position[0]), std::min(low.y, v.position[1]), std::min(low.z, v.position[2])};
    high = {std::max(high.x, v.position[0]), std::max(high.y, v.position[1]), std::max(high.z, v.position[2])};
  }
  float view_projection[16];
  Camera(low, high, static_cast<float>(width) / static_cast<float>(height), view_projection);

  gl::Image sheet;
  sheet.width = width * panels;
  sheet.height = height;
  sheet.rgba.assign(static_cast<size_t>(sheet.width) * height * 4, 0);
  gl::Image pixels;
  for (int panel = 0; panel < panels; ++panel) {
    Posed posed;
    const bool animated = panel >= 2;
    const float duration = character.animations.empty() ? 0 : character.animations[0].duration_s();
    if (animated && !Pose(character, 0, duration * static_cast<float>(panel - 2) / static_cast<float>(frames), &posed)) {
      return "the first clip does not evaluate";
    }
    const Posed& shown = animated ? posed : rest;
    target.Bind();
    glClearColor(0.16f, 0.17f, 0.19f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glBindVertexArray(array);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertex_count * sizeof(rt::SkinnedVertex)), shown.vertices.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(rt::SkinnedVertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_INT_2_10_10_10_REV, GL_TRUE, sizeof(rt::SkinnedVertex), reinterpret_cast<const void*>(12));
    glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
    const std::vector<float>& colours = panel == 1 ? heat : grey;
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(colours.size() * sizeof(float)), colours.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
    glUseProgram(mesh_program);
    glUniformMatrix4fv(glGetUniformLocation(mesh_program, "view_projection"), 1, GL_FALSE, view_projection);
    const bool skeleton = panel == 0;
    glUniform1f(glGetUniformLocation(mesh_program, "translucency"), skeleton ? 0.45f : 0.0f);
    if (skeleton) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    }
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.indices().size()), GL_UNSIGNED_INT, nullptr);
    glDisable(GL_BLEND);
    if (skeleton) {
      // Bones from each joint to its parent, and the joints, over the mesh.
      std::vector<float> lines, points;
      const auto position = [&](size_t j) { return &shown.models[j].m[12]; };
      for (size_t j = 0; j < shown.models.size(); ++j) {
        points.insert(points.end(), position(j), position(j) + 3);
        const int parent = character.skeleton.parents()[j];
        if (parent < 0) continue;
        lines.insert(lines.end(), position(static_cast<size_t>(parent)), position(static_cast<size_t>(parent)) + 3);
        lines.insert(lines.end(), position(j), position(j) + 3);
      }
      glDisable(GL_DEPTH_TEST);
      glEnable(GL_PROGRAM_POINT_SIZE);
      glUseProgram(line_program);
      glUniformMatrix4fv(glGetUniformLocation(line_program, "view_projection"), 1, GL_FALSE, view_projection);
      glDisableVertexAttribArray(1);
      glDisableVertexAttribArray(2);
      glBindBuffer(GL_ARRAY_BUFFER, buffers[3]);
      for (const auto& [data, mode, r, g, b] : {std::tuple{&lines, GL_LINES, 1.0f, 0.85f, 0.2f},
                                               std::tuple{&points, GL_POINTS, 1.0f, 0.3f, 0.2f}}) {
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data->size() * sizeof(float)), data->data(), GL_STREAM_DRAW);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
        glUniform3f(glGetUniformLocation(line_program, "color"), r, g, b);
        glDrawArrays(mode, 0, static_cast<GLsizei>(data->size() / 3));
      }
    }
    target.Read(&pixels);
    for (int y = 0; y < height; ++y) {
      std::memcpy(&sheet.rgba[(static_cast<size_t>(y) * sheet.width + static_cast<size_t>(panel) * width) * 4],
                  &pixels.rgba[static_cast<size_t>(y) * width * 4], static_cast<size_t>(width) * 4);
    }
  }
  glDeleteBuffers(4, buffers);
  glDeleteVertexArrays(1, &array);
  glDeleteProgram(mesh_program);
  glDeleteProgram(line_program);
  if (glGetError() != GL_NO_ERROR) return "OpenGL reported an error while rendering the preview";
  if (!gl::WritePng(sheet, png, &error)) return error;
  return {};
}

}  // namespace rigcook::cli
