#include "inspect.h"

#include <cstdio>
#include <sstream>

namespace rigcook::cli {
namespace {

std::string Quoted(const std::string& name) { return name.empty() ? "" : " '" + name + "'"; }

std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string Bytes(uint64_t bytes) {
  if (bytes >= (uint64_t{1} << 20)) return Fixed(bytes / 1048576.0, 2) + " MiB";
  if (bytes >= 1024) return Fixed(bytes / 1024.0, 1) + " KiB";
  return std::to_string(bytes) + " B";
}

}  // namespace

std::string DescribeScene(const Scene& scene) {
  const SceneStatistics statistics = ComputeStatistics(scene);
  std::ostringstream out;
  out << "file:        " << scene.source.path << "\n";
  out << "format:      " << scene.source.format
      << (scene.source.draco_compressed ? ", Draco-compressed (KHR_draco_mesh_compression)"
                                        : ", not Draco-compressed")
      << "\n";
  out << "size:        " << Bytes(scene.source.file_bytes) << " (" << scene.source.file_bytes
      << " bytes)\n";
  out << "nodes:       " << scene.nodes.size() << "\n";
  out << "meshes:      " << statistics.meshes << " (" << statistics.primitives << " primitives, "
      << statistics.vertices << " vertices, " << statistics.triangles << " triangles)\n";
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    out << "  mesh " << m << Quoted(mesh.name) << "\n";
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const Primitive& primitive = mesh.primitives[p];
      out << "    primitive " << p << ": " << primitive.vertex_count() << " vertices, "
          << primitive.triangle_count() << " triangles";
      if (!primitive.normals.empty()) out << ", normals";
      if (!primitive.texcoords.empty()) out << ", uv";
      if (primitive.skinned()) out << ", skinned";
      if (primitive.material >= 0) out << ", material " << primitive.material;
      out << "\n";
    }
  }
  out << "skins:       " << scene.skins.size() << " (" << statistics.joints << " joints)\n";
  for (size_t s = 0; s < scene.skins.size(); ++s) {
    const Skin& skin = scene.skins[s];
    out << "  skin " << s << Quoted(skin.name) << ": " << skin.joints.size() << " joints";
    if (!skin.joints.empty()) {
      const Node& first = scene.nodes[skin.joints.front()];
      out << ", first '" << (first.name.empty() ? "(unnamed)" : first.name) << "'";
    }
    out << "\n";
  }
  out << "animations:  " << scene.animations.size() << "\n";
  for (size_t a = 0; a < scene.animations.size(); ++a) {
    const Animation& animation = scene.animations[a];
    size_t keys = 0;
    for (const Channel& channel : animation.channels) keys += channel.key_count();
    out << "  clip " << a << Quoted(animation.name) << ": " << Fixed(animation.duration_s(), 3)
        << " s, " << animation.channels.size() << " channels, " << keys << " keys\n";
  }
  out << "materials:   " << scene.materials.size() << " (" << scene.textures.size()
      << " textures, " << scene.images.size() << " images)\n";
  return out.str();
}

}  // namespace rigcook::cli
