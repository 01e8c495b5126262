#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rigcook/mesh_repair.h"

namespace rigcook {
namespace {

TEST(ComputeVertexNormals, PointsAlongTheCounterClockwiseNormal) {
  const std::vector<Float3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
  const std::vector<Float3> normals = ComputeVertexNormals(positions, {0, 1, 2});
  for (int v = 0; v < 3; ++v) {
    EXPECT_NEAR(normals[v][2], 1.0f, 1e-6f);
  }
  // An unreferenced vertex gets a unit default rather than zero.
  EXPECT_FLOAT_EQ(normals[3][1], 1.0f);
}

TEST(ReduceInfluences, KeepsTheFourLargestAndRenormalizes) {
  const uint32_t joints[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  const float weights[8] = {0.05f, 0.3f, 0.1f, 0.2f, 0.15f, 0.05f, 0.1f, 0.05f};
  Joints4 out_joints;
  Float4 out_weights;
  EXPECT_EQ(ReduceInfluences(joints, weights, 8, 0, &out_joints, &out_weights),
            InfluenceRepair::kTruncated);
  // Largest first; the tie between joints 2 and 6 at 0.1 keeps the lower index.
  EXPECT_EQ(out_joints, (Joints4{1, 3, 4, 2}));
  const float sum = 0.3f + 0.2f + 0.15f + 0.1f;
  EXPECT_NEAR(out_weights[0], 0.3f / sum, 1e-6f);
  EXPECT_NEAR(out_weights[0] + out_weights[1] + out_weights[2] + out_weights[3], 1.0f, 1e-6f);
}

TEST(ReduceInfluences, ReportsRenormalizationAndEmptyVertices) {
  const uint32_t joints[4] = {3, 2, 0, 0};
  const float scaled[4] = {0.4f, 0.4f, 0, 0};
  Joints4 out_joints;
  Float4 out_weights;
  EXPECT_EQ(ReduceInfluences(joints, scaled, 4, 0, &out_joints, &out_weights),
            InfluenceRepair::kRenormalized);
  EXPECT_NEAR(out_weights[0], 0.5f, 1e-6f);
  EXPECT_EQ(out_joints[0], 2);  // tie at 0.4: lower joint index first

  const float none[4] = {0, -1, std::numeric_limits<float>::quiet_NaN(), 0};
  EXPECT_EQ(ReduceInfluences(joints, none, 4, 7, &out_joints, &out_weights), InfluenceRepair::kEmpty);
  EXPECT_EQ(out_joints, (Joints4{7, 0, 0, 0}));
  EXPECT_EQ(out_weights, (Float4{1, 0, 0, 0}));

  const float exact[4] = {0.75f, 0.25f, 0, 0};
  EXPECT_EQ(ReduceInfluences(joints, exact, 4, 0, &out_joints, &out_weights), InfluenceRepair::kNone);
}

}  // namespace
}  // namespace rigcook
