// rigcook-crowd: a crowd of cooked variants, each instance with its own clip,
// phase and speed, on a grid, animated and skinned by the runtime and drawn
// with OpenGL 3.3 core.
//
//   rigcook-crowd [--count N] [--cooked DIR] [--threads T] [--seed S]
//   rigcook-crowd --headless --frames K --out DIR [--width W --height H]
//
// With a display it opens a window (Escape closes it); --headless renders
// offscreen through EGL (Mesa's llvmpipe works) and writes frame_NNNN.png and
// contact_sheet.png into --out. Every frame prints its update (sampling and
// local-to-model), skinning and draw times. The update and draw loop
// allocates nothing. Links the runtime only, never the importer.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "crowd_renderer.h"
#include "rigcook/gl/gl_context.h"
#include "rigcook/gl/png_image.h"
#include "rigcook/runtime/character.h"
#include "rigcook/runtime/crowd.h"

namespace {

namespace rt = rigcook::runtime;
namespace sample = rigcook::sample;
namespace gl = rigcook::gl;
using Clock = std::chrono::steady_clock;

struct Options {
  int count = 200;
  bool headless = false;
  int frames = 0;  // 0: headless 8, window until closed
  std::string out = "out/crowd";
  std::string cooked = RIGCOOK_SAMPLE_COOKED_DIR;
  int width = 1280, height = 720;
  int threads = 0;  // 0: every core
  unsigned seed = 1;
  double fps = 30;
  bool background_only = false;
};

int Fail(const std::string& message) {
  std::fprintf(stderr, "rigcook-crowd: error: %s\n", message.c_str());
  return 1;
}

double Fraction(double x) { return x - std::floor(x); }

// Every cooked .glb in the folder, by name.
bool LoadCharacters(const std::string& folder, std::vector<std::unique_ptr<rt::Character>>* characters,
                    std::vector<std::string>* names, std::string* error) {
  std::error_code code;
  if (!std::filesystem::is_directory(folder, code)) {
    *error = folder + ": no such folder of cooked variants (build the sample to cook them, or pass --cooked)";
    return false;
  }
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(folder, code)) {
    if (entry.path().extension() == ".glb") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  for (const auto& path : paths) {
    auto character = std::make_unique<rt::Character>();
    const rt::LoadResult loaded = rt::LoadCharacterFile(path.string(), character.get());
    if (!loaded.ok()) {
      *error = loaded.message + " (" + rt::ToString(loaded.status) + ")";
      return false;
    }
    names->push_back(path.stem().string());
    characters->push_back(std::move(character));
  }
  if (characters->empty()) {
    *error = folder + ": no cooked .glb files in it";
    return false;
  }
  return true;
}

// Instances on a grid facing the camera (+Z), each with its own variant, clip,
// phase and speed; and a camera that frames the grid.
std::vector<rt::CrowdInstance> Arrange(const std::vector<std::unique_ptr<rt::Character>>& characters, const Options& options,
                                       sample::Camera* camera) {
  const int columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(1.6 * options.count))));
  const int rows = std::max(1, (options.count + columns - 1) / columns);
  const float spacing_x = 1.9f, spacing_z = 1.7f;
  std::vector<rt::CrowdInstance> instances(static_cast<size_t>(options.count));
  for (int i = 0; i < options.count; ++i) {
    rt::CrowdInstance& instance = instances[static_cast<size_t>(i)];
    const double hash = Fraction(0.6180339887 * (i + 1) + 0.1234 * options.seed);
    instance.character = static_cast<int>((static_cast<unsigned>(i) * 7u + options.seed) % characters.size());
    const rt::Character& character = *characters[static_cast<size_t>(instance.character)];
    instance.clip = static_cast<int>(static_cast<unsigned>(std::floor(hash * 1000)) % std::max<size_t>(1, character.animations.size()));
    const float duration = character.animations.empty() ? 1.0f : character.animations[static_cast<size_t>(instance.clip)].duration_s();
    instance.time_offset_s = static_cast<float>(Fraction(hash * 7.31)) * duration;
    instance.speed = 0.85f + 0.3f * static_cast<float>(Fraction(hash * 3.7));
    const int column = i % columns, row = i / columns;
    instance.placement.m[12] = (static_cast<float>(column) - 0.5f * static_cast<float>(columns - 1)) * spacing_x +
                               0.35f * static_cast<float>(row % 2);
    instance.placement.m[14] = -static_cast<float>(row) * spacing_z;
  }
  const float width = static_cast<float>(columns) * spacing_x;
  const float depth = static_cast<float>(rows) * spacing_z;
  const float aspect = static_cast<float>(options.width) / static_cast<float>(options.height);
  const float horizontal_half = std::atan(std::tan(camera->vertical_fov_degrees * 3.14159265f / 360.0f) * aspect);
  const float distance = std::max(3.5f, 0.45f * width / std::tan(horizontal_half));
  camera->eye[0] = 0;
  camera->eye[1] = 1.2f + 0.3f * distance;
  camera->eye[2] = distance;
  camera->target[0] = 0;
  camera->target[1] = 0.7f;
  camera->target[2] = -0.45f * depth;
  return instances;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"rigcook-crowd: a crowd of cooked variants, animated and skinned by rigcook's runtime"};
  app.add_option("--count", options.count, "Instances")->check(CLI::Range(0, 100000))->capture_default_str();
  app.add_flag("--headless", options.headless, "Render offscreen (EGL) and write PNG frames");
  app.add_option("--frames", options.frames, "Frames to render (headless default 8; window: until closed)")->check(CLI::Range(0, 100000));
  app.add_option("--out", options.out, "Folder for the headless frames")->capture_default_str();
  app.add_option("--cooked", options.cooked, "Folder of cooked .glb variants")->capture_default_str();
  app.add_option("--width", options.width, "Image width")->check(CLI::Range(64, 8192))->capture_default_str();
  app.add_option("--height", options.height, "Image height")->check(CLI::Range(64, 8192))->capture_default_str();
  app.add_option("--threads", options.threads, "Update threads (0: every core)")->check(CLI::Range(0, 256));
  app.add_option("--seed", options.seed, "Picks variants, clips, phases and speeds")->capture_default_str();
  app.add_option("--fps", options.fps, "Headless: clip time per frame is 1/fps")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  app.add_flag("--background-only", options.background_only,
               "Draw the scene without the characters (a reference frame for image comparisons)");
  CLI11_PARSE(app, argc, argv);
  if (options.headless && options.frames == 0) options.frames = 8;

  std::vector<std::unique_ptr<rt::Character>> characters;
  std::vector<std::string> names;
  std::string error;
  if (!LoadCharacters(options.cooked, &characters, &names, &error)) return Fail(error);
  std::printf("rigcook-crowd: %zu variants from %s:", characters.size(), options.cooked.c_str());
  for (size_t c = 0; c < names.size(); ++c) {
    std::printf(" %s (%zu vertices, %d joints, %zu clips)", names[c].c_str(), characters[c]->mesh.vertices().size(),
                characters[c]->skeleton.joint_count(), characters[c]->animations.size());
  }
  std::printf("\n");

  sample::Camera camera;
  const std::vector<rt::CrowdInstance> instances = Arrange(characters, options, &camera);
  std::vector<const rt::Character*> pointers;
  for (const auto& character : characters) pointers.push_back(character.get());
  rt::Crowd crowd(rt::Span<const rt::Character* const>(pointers.data(), pointers.size()), instances);
  const int threads = options.threads > 0 ? options.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  rt::WorkerPool pool(threads);

  std::unique_ptr<gl::GlContext> gl =
      options.headless ? gl::GlContext::CreateHeadless(&error)
                       : gl::GlContext::CreateWindow(options.width, options.height, "rigcook crowd", &error);
  if (!gl) return Fail(error);
  sample::CrowdRenderer renderer;
  if (!renderer.Initialize(crowd, options.headless ? options.width : 0, options.headless ? options.height : 0, &error)) {
    return Fail(error);
  }
  std::printf("rigcook-crowd: %d instances, %zu vertices, %d threads, skinning path %s, %s\n", crowd.instance_count(),
              crowd.total_vertices(), pool.thread_count(), rt::ToString(rt::BestSkinningPath()), gl->Describe().c_str());

  std::error_code code;
  if (options.headless) {
    std::filesystem::create_directories(options.out, code);
    if (code) return Fail(options.out + ": cannot create the folder");
  }
  std::vector<gl::Image> frames;
  gl::Image image;
  const auto start = Clock::now();
  double update_total = 0, skinning_total = 0, draw_total = 0;
  int frame = 0;
  for (; (options.frames == 0 || frame < options.frames) && gl->KeepRunning(); ++frame) {
    const float time_s = options.headless ? static_cast<float>(frame / options.fps)
                                          : std::chrono::duration<float>(Clock::now() - start).count();
    if (!crowd.Update(time_s, pool)) return Fail("a runtime job refused its input");
    const auto draw_start = Clock::now();
    int width = options.width, height = options.height;
    gl->FramebufferSize(&width, &height);
    renderer.Draw(crowd, camera, width, height, !options.background_only);
    gl->Present();
    const double draw_ms = std::chrono::duration<double, std::milli>(Clock::now() - draw_start).count();
    update_total += crowd.animation_ms();
    skinning_total += crowd.skinning_ms();
    draw_total += draw_ms;
    if (options.headless) {
      std::printf("frame %d: t %.3f s, update %.2f ms, skinning %.2f ms, draw %.1f ms\n", frame, time_s, crowd.animation_ms(),
                  crowd.skinning_ms(), draw_ms);
      renderer.ReadPixels(&image);
      char name[64];
      std::snprintf(name, sizeof(name), "frame_%04d.png", frame);
      if (!gl::WritePng(image, (std::filesystem::path(options.out) / name).string(), &error)) return Fail(error);
      frames.push_back(image);
    } else if (frame % 60 == 59) {
      std::printf("frames %d-%d: update %.2f ms, skinning %.2f ms, draw %.1f ms (means)\n", frame - 59, frame,
                  update_total / (frame + 1), skinning_total / (frame + 1), draw_total / (frame + 1));
    }
  }
  if (frame > 0) {
    std::printf("rigcook-crowd: %d frames; means: update %.2f ms, skinning %.2f ms, draw %.1f ms\n", frame, update_total / frame,
                skinning_total / frame, draw_total / frame);
  }
  if (options.headless && !frames.empty()) {
    const gl::Image sheet = gl::ContactSheet(frames, std::min(4, static_cast<int>(frames.size())), 2);
    const std::string sheet_path = (std::filesystem::path(options.out) / "contact_sheet.png").string();
    if (!gl::WritePng(sheet, sheet_path, &error)) return Fail(error);
    std::printf("rigcook-crowd: frames in %s (contact sheet %s)\n", options.out.c_str(), sheet_path.c_str());
  }
  return 0;
}
