#include "core/behaviour/speech_estimate.h"

#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

TEST(SpeechEstimateTest, WordsAtTheRatePlusPunctuationPauses) {
  EXPECT_DOUBLE_EQ(EstimateSpeechDuration(""), 0.0);
  EXPECT_DOUBLE_EQ(EstimateSpeechDuration(" ... !"), 0.0);
  // 6 words at 175 wpm; a comma pause and a sentence pause between words, none at the end.
  EXPECT_NEAR(EstimateSpeechDuration("Hello, GR1. Happy to meet you!"),
              6 * 60.0 / 175.0 + 0.12 + 0.25, 1e-12);
  EXPECT_NEAR(EstimateSpeechDuration("I'm a little teapot", 120.0), 4 * 0.5, 1e-12);
  // A faster rate is shorter.
  EXPECT_LT(EstimateSpeechDuration("one two three", 300.0),
            EstimateSpeechDuration("one two three", 150.0));
}

}  // namespace
}  // namespace rehearse::core
