// rigcook preview: a picture of a cooked variant to check by eye, rendered
// headless (EGL) with the runtime: the bind pose with the skeleton drawn over
// it, a heat map of each vertex's strongest joint, then a strip of frames of
// the first clip, all in one row from the same camera.
#pragma once

#include <string>

namespace rigcook::cli {

struct PreviewOptions {
  int frames = 6;           // of the first clip, evenly over its length
  int panel_width = 300;    // pixels per panel
  int panel_height = 300;
};

// Renders `glb` into the PNG `png` (written atomically). Returns an empty
// string on success, else the error.
std::string RenderPreview(const std::string& glb, const std::string& png, const PreviewOptions& options);

}  // namespace rigcook::cli
