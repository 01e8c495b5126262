#include <gtest/gtest.h>

#include "landmarks.h"

namespace rigcook::clone {
namespace {

const char* kGood = R"({
  "landmarks": [
    {"name": "head_top", "position": [0, 1.7, 0]},
    {"name": "l_hand_tip", "position": [0.8, 1.4, 0]},
    {"name": "l_toe", "position": [0.1, 0, 0.1]},
    {"name": "crotch", "position": [0, 0.8, 0]},
    {"name": "r_toe", "position": [-0.1, 0, 0.1]},
    {"name": "r_hand_tip", "position": [-0.8, 1.4, 0]},
    {"name": "navel", "position": [0, 1.0, 0.1]}
  ]
})";

TEST(Landmarks, ParsesNamesPositionsAndCuts) {
  std::string text = kGood;
  text.insert(text.rfind('}'), R"(, "cuts": [["head_top", "l_hand_tip", "crotch"]])");
  StatusOr<LandmarkSet> set = ParseLandmarks(text, "body.landmarks.json");
  ASSERT_TRUE(set.ok()) << set.status().message();
  EXPECT_EQ(set->landmarks.size(), 7u);
  EXPECT_EQ(set->IndexOf("navel"), 6);
  EXPECT_DOUBLE_EQ(set->landmarks[1].position.x(), 0.8);
  ASSERT_EQ(set->cuts.size(), 1u);
  EXPECT_EQ(set->cuts[0][2], "crotch");
}

struct BadLandmarks {
  const char* name;
  const char* text;
  const char* expected;
};

const BadLandmarks kBad[] = {
    {"syntax", "{\"landmarks\": [", "syntax"},
    {"nan_literal", R"({"landmarks": [{"name": "a", "position": [NaN, 0, 0]}]})", "syntax"},
    {"infinite", R"({"landmarks": [{"name": "a", "position": [1e999, 0, 0]}]})", "number"},
    {"duplicate", R"({"landmarks": [{"name": "a", "position": [0, 0, 0]}, {"name": "a", "position": [1, 0, 0]}]})",
     "twice"},
    {"no_name", R"({"landmarks": [{"position": [0, 0, 0]}]})", "landmark 0"},
    {"short_position", R"({"landmarks": [{"name": "a", "position": [0, 0]}]})", "'a'"},
    {"string_coordinate", R"({"landmarks": [{"name": "a", "position": [0, "1", 0]}]})", "'a'"},
    {"unknown_cut_name",
     R"({"landmarks": [{"name": "a", "position": [0, 0, 0]}], "cuts": [["a", "b", "c"]]})", "'b'"},
    {"two_anchor_loop",
     R"({"landmarks": [{"name": "a", "position": [0, 0, 0]}, {"name": "b", "position": [1, 0, 0]}], "cuts": [["a", "b"]]})",
     "at least 3"},
    {"repeated_anchor",
     R"({"landmarks": [{"name": "a", "position": [0, 0, 0]}, {"name": "b", "position": [1, 0, 0]}], "cuts": [["a", "b", "a"]]})",
     "twice"},
    {"not_an_object", "[1, 2, 3]", "not an object"},
};

void PrintTo(const BadLandmarks& bad, std::ostream* out) { *out << bad.name; }

class LandmarksBad : public ::testing::TestWithParam<BadLandmarks> {};

TEST_P(LandmarksBad, IsRefusedNamingFileAndObject) {
  StatusOr<LandmarkSet> set = ParseLandmarks(GetParam().text, "bad.landmarks.json");
  ASSERT_FALSE(set.ok());
  EXPECT_NE(set.status().message().find("bad.landmarks.json"), std::string::npos) << set.status().message();
  EXPECT_NE(set.status().message().find(GetParam().expected), std::string::npos) << set.status().message();
}

INSTANTIATE_TEST_SUITE_P(Corpus, LandmarksBad, ::testing::ValuesIn(kBad),
                         [](const ::testing::TestParamInfo<BadLandmarks>& param) {
                           return std::string(param.param.name);
                         });

TEST(Landmarks, MatchingNeedsTheSameNamesAndGivesTheDefaultLoop) {
  StatusOr<LandmarkSet> reference = ParseLandmarks(kGood, "ref.json");
  StatusOr<LandmarkSet> target = ParseLandmarks(kGood, "target.json");
  ASSERT_TRUE(reference.ok() && target.ok());
  StatusOr<std::vector<std::vector<std::string>>> loops = MatchLandmarks(*reference, *target);
  ASSERT_TRUE(loops.ok()) << loops.status().message();
  EXPECT_EQ(loops->front(), DefaultSilhouetteLoop());

  target->landmarks.pop_back();  // the target lacks "navel"
  StatusOr<std::vector<std::vector<std::string>>> mismatch = MatchLandmarks(*reference, *target);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.status().message().find("'navel'"), std::string::npos);
  EXPECT_NE(mismatch.status().message().find("target.json"), std::string::npos);
}

TEST(Landmarks, NoCutsAndNoSilhouetteLandmarksIsAClearError) {
  StatusOr<LandmarkSet> set = ParseLandmarks(R"({"landmarks": [{"name": "a", "position": [0, 0, 0]}]})", "few.json");
  ASSERT_TRUE(set.ok());
  StatusOr<std::vector<std::vector<std::string>>> loops = MatchLandmarks(*set, *set);
  ASSERT_FALSE(loops.ok());
  EXPECT_NE(loops.status().message().find("head_top"), std::string::npos) << loops.status().message();
}

TEST(Landmarks, SnapsToTheNearestVertexAndRefusesFarOnes) {
  StatusOr<LandmarkSet> set = ParseLandmarks(R"({"landmarks": [{"name": "tip", "position": [0.9, 0.1, 0]}]})", "s.json");
  ASSERT_TRUE(set.ok());
  Eigen::MatrixXd V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  StatusOr<std::vector<int>> snapped = SnapLandmarks(*set, V, 0.5);
  ASSERT_TRUE(snapped.ok());
  EXPECT_EQ(snapped->front(), 1);
  StatusOr<std::vector<int>> far = SnapLandmarks(*set, V, 0.05);
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.status().message().find("'tip'"), std::string::npos);
}

}  // namespace
}  // namespace rigcook::clone
