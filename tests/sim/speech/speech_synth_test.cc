#include "sim/speech/speech_synth.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace rehearse::sim {
namespace {

double Rms(const std::vector<int16_t>& samples, size_t from, size_t to) {
  double sum = 0;
  for (size_t i = from; i < to; ++i) sum += static_cast<double>(samples[i]) * samples[i];
  return to > from ? std::sqrt(sum / static_cast<double>(to - from)) : 0.0;
}

TEST(SpeechSynthTest, SentenceGivesAudibleSpeechOfPlausibleLength) {
  const std::string text = "Hello, I am a humanoid robot and I am rehearsing.";
  const SpeechAudio audio = SynthesizeSpeech(text);
  EXPECT_EQ(audio.sample_rate_hz, 22050);
  // Nine words at 165 words per minute: a few seconds.
  EXPECT_GT(audio.duration_s(), 1.5);
  EXPECT_LT(audio.duration_s(), 6.0);
  EXPECT_GT(Rms(audio.samples, 0, audio.samples.size()), 300.0) << "speech is not silent";
  EXPECT_EQ(audio.text, text);
}

TEST(SpeechSynthTest, PhonemeEventsAreInTimeOrderAndInsideTheAudio) {
  const SpeechAudio audio = SynthesizeSpeech("Good morning. Nice to meet you.");
  ASSERT_GT(audio.phonemes.size(), 10u);
  for (size_t i = 0; i < audio.phonemes.size(); ++i) {
    const PhonemeEvent& p = audio.phonemes[i];
    EXPECT_FALSE(p.phoneme.empty());
    EXPECT_GE(p.sample, 0);
    EXPECT_LE(p.sample, static_cast<int64_t>(audio.samples.size()));
    EXPECT_NEAR(p.time_s, static_cast<double>(p.sample) / audio.sample_rate_hz, 1e-12);
    if (i > 0) {
      EXPECT_GE(p.time_s, audio.phonemes[i - 1].time_s) << "event " << i;
    }
  }
  // Not all at once: they spread over the utterance.
  EXPECT_GT(audio.phonemes.back().time_s - audio.phonemes.front().time_s, 0.6 * audio.duration_s());
  // Where a vowel sounds, the audio is louder than the silence before the first phoneme.
  const auto vowel = std::find_if(audio.phonemes.begin(), audio.phonemes.end(),
                                  [](const PhonemeEvent& p) { return p.phoneme == "U"; });
  ASSERT_NE(vowel, audio.phonemes.end()) << "'good' has the vowel U";
  const auto at = static_cast<size_t>(vowel->sample);
  EXPECT_GT(Rms(audio.samples, at, at + 1000), 1000.0);
  EXPECT_LT(Rms(audio.samples, 0, 100), 200.0);

  ASSERT_EQ(audio.words.size(), 6u);
  EXPECT_EQ(audio.words[0].text_offset, 0);
  EXPECT_EQ(audio.words[1].text_offset, 5);  // "morning"
  for (size_t i = 1; i < audio.words.size(); ++i) {
    EXPECT_GT(audio.words[i].time_s, audio.words[i - 1].time_s);
  }
}

TEST(SpeechSynthTest, SameTextGivesTheSamePhonemesAndNearlyTheSameLength) {
  const SpeechAudio a = SynthesizeSpeech("Let us play the drums.");
  const SpeechAudio b = SynthesizeSpeech("Let us play the drums.");
  ASSERT_EQ(a.phonemes.size(), b.phonemes.size());
  for (size_t i = 0; i < a.phonemes.size(); ++i) {
    EXPECT_EQ(a.phonemes[i].phoneme, b.phonemes[i].phoneme);
  }
  EXPECT_NEAR(a.duration_s(), b.duration_s(), 0.01 * a.duration_s());
  SpeechOptions fast;
  fast.rate_wpm = 320;
  EXPECT_LT(SynthesizeSpeech("Let us play the drums.", fast).duration_s(), 0.8 * a.duration_s());
}

// FNV-1a of the samples a child process synthesises, read back through a pipe.
uint64_t SynthesizeInChild(const std::string& text) {
  int fds[2];
  if (::pipe(fds) != 0) return 0;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    uint64_t hash = 14695981039346656037ull;
    for (int16_t s : SynthesizeSpeech(text).samples) {
      hash = (hash ^ static_cast<uint16_t>(s)) * 1099511628211ull;
    }
    const ssize_t written = ::write(fds[1], &hash, sizeof(hash));
    ::_exit(written == sizeof(hash) ? 0 : 1);
  }
  ::close(fds[1]);
  uint64_t hash = 0;
  const ssize_t got = ::read(fds[0], &hash, sizeof(hash));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return got == sizeof(hash) && WIFEXITED(status) && WEXITSTATUS(status) == 0 ? hash : 0;
}

TEST(SpeechSynthTest, SameHistoryGivesIdenticalSamples) {
  // espeak-ng keeps pitch-flutter state from one utterance to the next, so the samples depend
  // on what the process said before: two processes in the same state say it identically (no
  // clock, no unseeded randomness), which is what makes a scenario run replay exactly.
  SynthesizeSpeech("Warm up.");
  const uint64_t first = SynthesizeInChild("Let us play the drums.");
  const uint64_t second = SynthesizeInChild("Let us play the drums.");
  EXPECT_NE(first, 0u);
  EXPECT_EQ(first, second);
}

TEST(SpeechSynthTest, EmptyTextIsSilenceAndBadOptionsAreRefused) {
  const SpeechAudio empty = SynthesizeSpeech("");
  EXPECT_TRUE(empty.samples.empty());
  EXPECT_TRUE(empty.phonemes.empty());
  SpeechOptions slow;
  slow.rate_wpm = 10;
  EXPECT_THROW(SynthesizeSpeech("hi", slow), std::invalid_argument);
  SpeechOptions pitch;
  pitch.pitch = 101;
  EXPECT_THROW(SynthesizeSpeech("hi", pitch), std::invalid_argument);
  SpeechOptions voice;
  voice.voice = "klingon-imperial";
  EXPECT_THROW(SynthesizeSpeech("hi", voice), std::runtime_error);
  // A refused voice leaves the synthesiser usable.
  EXPECT_GT(SynthesizeSpeech("hi").samples.size(), 1000u);
}

}  // namespace
}  // namespace rehearse::sim
