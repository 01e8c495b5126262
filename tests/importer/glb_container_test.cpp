#include <gtest/gtest.h>

#include "rigcook/glb_container.h"

namespace rigcook {
namespace {

TEST(GlbContainer, AssemblesAndParsesBack) {
  const std::string json = "{\"asset\":{\"version\":\"2.0\"}} x";  // not a multiple of 4
  const std::vector<uint8_t> bin = {1, 2, 3, 4, 5};
  const std::vector<uint8_t> glb = AssembleGlb(json, bin);
  ASSERT_EQ(glb.size() % 4, 0u);
  StatusOr<GlbChunks> chunks = ParseGlb(glb.data(), glb.size(), "a.glb");
  ASSERT_TRUE(chunks.ok()) << chunks.status().message();
  const std::string stored(reinterpret_cast<const char*>(chunks->json), chunks->json_size);
  EXPECT_EQ(stored.size() % 4, 0u);
  EXPECT_EQ(stored.substr(0, json.size()), json);
  EXPECT_EQ(stored.find_first_not_of(' ', json.size()), std::string::npos) << "padded with spaces";
  ASSERT_NE(chunks->bin, nullptr);
  EXPECT_EQ(chunks->bin_size, 8u);  // padded with zeros
  EXPECT_EQ(chunks->bin[4], 5);
  EXPECT_EQ(chunks->bin[5], 0);
}

TEST(GlbContainer, RefusesEveryTruncation) {
  const std::vector<uint8_t> glb = AssembleGlb("{\"asset\":{\"version\":\"2.0\"}}", {9, 9, 9, 9});
  for (size_t size = 0; size < glb.size(); ++size) {
    StatusOr<GlbChunks> chunks = ParseGlb(glb.data(), size, "cut.glb");
    EXPECT_FALSE(chunks.ok()) << "accepted a GLB cut to " << size << " bytes";
    if (!chunks.ok()) {
      EXPECT_NE(chunks.status().message().find("cut.glb"), std::string::npos);
    }
  }
}

TEST(GlbContainer, RefusesWrongVersionAndMagic) {
  std::vector<uint8_t> glb = AssembleGlb("{}", {});
  glb[4] = 1;
  EXPECT_EQ(ParseGlb(glb.data(), glb.size(), "v1.glb").status().code(), StatusCode::kUnsupported);
  glb[0] = 'x';
  EXPECT_FALSE(ParseGlb(glb.data(), glb.size(), "magic.glb").ok());
  EXPECT_FALSE(LooksLikeGlb(glb.data(), glb.size()));
}

TEST(GlbContainer, RefusesALengthLargerThanTheChunkHolds) {
  std::vector<uint8_t> glb = AssembleGlb("{\"asset\":{}}", {1, 2, 3, 4});
  glb[12] = 0xFF;  // JSON chunk length, low byte
  glb[13] = 0xFF;
  EXPECT_FALSE(ParseGlb(glb.data(), glb.size(), "long.glb").ok());
}

}  // namespace
}  // namespace rigcook
