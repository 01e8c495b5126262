// rigcook-crowd --headless: renders frames through EGL, and they show a crowd
// that moves.
#include <gtest/gtest.h>

#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace rigcook {
namespace {

struct Rgb {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // width * height * 3
};

Rgb ReadPng(const std::string& path) {
  Rgb image;
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    ADD_FAILURE() << path << ": not a readable PNG";
    return image;
  }
  png.format = PNG_FORMAT_RGB;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.pixels.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.pixels.data(), 0, nullptr)) {
    ADD_FAILURE() << path << ": PNG decoding failed";
    image = Rgb();
  }
  return image;
}

// Fraction of pixels whose colours differ by more than `threshold` (sum over channels).
double Differing(const Rgb& a, const Rgb& b, int threshold) {
  if (a.pixels.size() != b.pixels.size() || a.pixels.empty()) return -1;
  size_t count = 0;
  for (size_t p = 0; p < a.pixels.size(); p += 3) {
    int difference = 0;
    for (int c = 0; c < 3; ++c) difference += std::abs(int(a.pixels[p + c]) - int(b.pixels[p + c]));
    count += difference > threshold ? 1 : 0;
  }
  return static_cast<double>(count) / static_cast<double>(a.pixels.size() / 3);
}

testing::CommandResult RunCrowd(const std::string& arguments) {
  const testing::CommandResult result = testing::RunProgram(RIGCOOK_CROWD, arguments);
  EXPECT_EQ(result.exit_code, 0) << result.standard_output << result.standard_error;
  return result;
}

TEST(Crowd, HeadlessFramesShowACrowdInMotion) {
#if defined(__SANITIZE_ADDRESS__)
  // Sanitized builds: Mesa's llvmpipe keeps allocations it never frees (in its
  // JIT-compiled code, no frames to suppress by name); they are not rigcook's.
  setenv("ASAN_OPTIONS", "detect_leaks=0", 1);
#endif
  const std::string empty = testing::ScratchPath("empty");
  const std::string crowd = testing::ScratchPath("crowd");
  const std::string common = " --headless --count 12 --seed 3 --width 320 --height 200 --fps 10";
  // The same scene and camera without the characters, then with them.
  RunCrowd(common + " --frames 1 --background-only --out " + testing::ShellQuote(empty));
  const testing::CommandResult run = RunCrowd(common + " --frames 3 --out " + testing::ShellQuote(crowd));
  EXPECT_NE(run.standard_output.find("frame 2:"), std::string::npos) << run.standard_output;
  EXPECT_NE(run.standard_output.find("skinning"), std::string::npos) << "per-frame timings are printed";
  ASSERT_TRUE(testing::FileExists(crowd + "/contact_sheet.png"));
  const Rgb background = ReadPng(empty + "/frame_0000.png");
  std::vector<Rgb> frames;
  for (int f = 0; f < 3; ++f) frames.push_back(ReadPng(crowd + "/frame_000" + std::to_string(f) + ".png"));
  ASSERT_EQ(background.width, 320);
  ASSERT_EQ(background.height, 200);
  for (int f = 0; f < 3; ++f) {
    const double coverage = Differing(background, frames[static_cast<size_t>(f)], 24);
    std::printf("frame %d: characters cover %.1f%% of the image\n", f, 100 * coverage);
    EXPECT_GT(coverage, 0.02) << "frame " << f << ": the characters are missing or tiny";
    EXPECT_LT(coverage, 0.6) << "frame " << f << ": the characters fill the image (camera inside them?)";
  }
  const double changed = Differing(frames[0], frames[2], 24);
  std::printf("frames 0 and 2 differ in %.2f%% of their pixels\n", 100 * changed);
  EXPECT_GT(changed, 0.002) << "the crowd does not move";
}

TEST(Crowd, RefusesAFolderWithoutCookedFiles) {
  const std::string folder = testing::ScratchPath("no_cooked_files");
  std::filesystem::create_directories(folder);
  testing::WriteFileBytes(folder + "/readme.txt", "nothing cooked here");
  const testing::CommandResult result = testing::RunProgram(
      RIGCOOK_CROWD, "--headless --frames 1 --cooked " + testing::ShellQuote(folder) + " --out " + testing::ShellQuote(folder));
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.standard_error.find("no cooked .glb"), std::string::npos) << result.standard_error;
}

}  // namespace
}  // namespace rigcook
