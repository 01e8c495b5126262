// rigcook/gl/png_image.h: RGBA8 images rendered headless: PNG writing
// (libpng) and a contact sheet of several frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rigcook::gl {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, top row first
};

// Writes the image as an 8-bit RGB PNG, to a temporary file renamed into place.
bool WritePng(const Image& image, const std::string& path, std::string* error);

// The frames side by side in rows of `columns`, each shrunk by `shrink` (box
// filter), with a 4-pixel dark border.
Image ContactSheet(const std::vector<Image>& frames, int columns, int shrink);

}  // namespace rigcook::gl
