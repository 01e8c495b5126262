#include "rigcook/gl/png_image.h"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace rigcook::gl {

bool WritePng(const Image& image, const std::string& path, std::string* error) {
  const std::string temporary = path + ".tmp-png";
  FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) {
    *error = path + ": cannot be written";
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::vector<uint8_t> row(static_cast<size_t>(image.width) * 3);
  volatile bool ok = png && info;
  if (ok && setjmp(png_jmpbuf(png)) == 0) {
    png_init_io(png, file);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) {
      const uint8_t* source = image.rgba.data() + static_cast<size_t>(y) * image.width * 4;
      for (int x = 0; x < image.width; ++x) std::copy(source + 4 * x, source + 4 * x + 3, row.begin() + 3 * x);
      png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
  } else {
    ok = false;
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  ok = (std::fclose(file) == 0) && ok;
  std::error_code code;
  if (ok) std::filesystem::rename(temporary, path, code);
  if (!ok || code) {
    std::filesystem::remove(temporary, code);
    *error = path + ": PNG writing failed";
    return false;
  }
  return true;
}

Image ContactSheet(const std::vector<Image>& frames, int columns, int shrink) {
  Image sheet;
  if (frames.empty()) return sheet;
  const int border = 4;
  const int cell_width = frames[0].width / shrink, cell_height = frames[0].height / shrink;
  const int rows = (static_cast<int>(frames.size()) + columns - 1) / columns;
  const int used_columns = std::min(columns, static_cast<int>(frames.size()));
  sheet.width = used_columns * (cell_width + border) + border;
  sheet.height = rows * (cell_height + border) + border;
  sheet.rgba.assign(static_cast<size_t>(sheet.width) * sheet.height * 4, 24);
  for (size_t f = 0; f < frames.size(); ++f) {
    const Image& frame = frames[f];
    const int left = border + static_cast<int>(f % static_cast<size_t>(columns)) * (cell_width + border);
    const int top = border + static_cast<int>(f / static_cast<size_t>(columns)) * (cell_height + border);
    for (int y = 0; y < cell_height; ++y) {
      for (int x = 0; x < cell_width; ++x) {
        int sum[4] = {0, 0, 0, 0};
        for (int dy = 0; dy < shrink; ++dy) {
          for (int dx = 0; dx < shrink; ++dx) {
            const uint8_t* p = frame.rgba.data() + (static_cast<size_t>(y * shrink + dy) * frame.width + (x * shrink + dx)) * 4;
            for (int c = 0; c < 4; ++c) sum[c] += p[c];
          }
        }
        uint8_t* q = sheet.rgba.data() + (static_cast<size_t>(top + y) * sheet.width + (left + x)) * 4;
        for (int c = 0; c < 4; ++c) q[c] = static_cast<uint8_t>(sum[c] / (shrink * shrink));
      }
    }
  }
  return sheet;
}

}  // namespace rigcook::gl
