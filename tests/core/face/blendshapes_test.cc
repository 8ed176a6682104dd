#include "core/face/blendshapes.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

TEST(BlendshapesTest, AppleOrderStartsWithEyeBlinkLeftAndHoldsFiftyTwoNames) {
  EXPECT_EQ(kArkitNames.front(), "eyeBlinkLeft");
  EXPECT_EQ(kArkitNames.back(), "tongueOut");
  EXPECT_EQ(std::set<std::string_view>(kArkitNames.begin(), kArkitNames.end()).size(), 52u);
  EXPECT_EQ(kArkitNames[kFirstLipIndex], "jawForward");
  EXPECT_EQ(kArkitNames[kLastLipIndex], "mouthUpperUpRight");
  EXPECT_EQ(kArkitNames[kBlinkRightIndex], "eyeBlinkRight");
  EXPECT_FALSE(IsLipCoefficient(kTongueOutIndex));
  EXPECT_TRUE(IsLipCoefficient(FindBlendshape("jawOpen")));
  EXPECT_FALSE(IsLipCoefficient(FindBlendshape("browInnerUp")));
}

TEST(BlendshapesTest, OtherOrdersHoldTheSameNamesElsewhere) {
  const std::vector<std::string>& emotalk = BlendshapeOrderNames(BlendshapeOrder::kEmoTalk);
  ASSERT_EQ(emotalk.size(), 52u);
  EXPECT_TRUE(std::is_sorted(emotalk.begin(), emotalk.end()));
  EXPECT_EQ(emotalk.front(), "browDownLeft");
  const std::vector<std::string>& mediapipe = BlendshapeOrderNames(BlendshapeOrder::kMediaPipe);
  ASSERT_EQ(mediapipe.size(), 52u);
  EXPECT_EQ(mediapipe.front(), "_neutral");
  EXPECT_EQ(std::count(mediapipe.begin(), mediapipe.end(), "tongueOut"), 0);
  const std::vector<int>& indices = BlendshapeOrderIndices(BlendshapeOrder::kMediaPipe);
  EXPECT_EQ(indices.front(), -1);
  for (size_t i = 1; i < indices.size(); ++i) {
    EXPECT_EQ(kArkitNames[static_cast<size_t>(indices[i])], mediapipe[i]);
  }
  std::vector<int> apple = BlendshapeOrderIndices(BlendshapeOrder::kApple);
  for (int i = 0; i < 52; ++i) EXPECT_EQ(apple[static_cast<size_t>(i)], i);
}

TEST(BlendshapesTest, NamesMatchCaseInsensitively) {
  EXPECT_EQ(FindBlendshape("EyeBlinkLeft"), 0);
  EXPECT_EQ(FindBlendshape("eyeblinkleft"), 0);
  EXPECT_EQ(FindBlendshape("eyeBlinkLft"), -1);
  EXPECT_EQ(FindFaceInput("HeadPitch"), kNumBlendshapes + 1);
  EXPECT_EQ(FaceInputName(kNumBlendshapes + 2), "headRoll");
  EXPECT_EQ(PascalCase("mouthSmileLeft"), "MouthSmileLeft");
}

TEST(BlendshapesTest, OrderNamesParseAndUnknownOnesAreRefused) {
  EXPECT_EQ(ParseBlendshapeOrder("EmoTalk"), BlendshapeOrder::kEmoTalk);
  EXPECT_EQ(ParseBlendshapeOrder("mediapipe"), BlendshapeOrder::kMediaPipe);
  EXPECT_THROW(ParseBlendshapeOrder("alphabetical"), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
