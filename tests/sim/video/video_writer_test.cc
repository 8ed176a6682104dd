#include "sim/video/video_writer.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/video/media_probe.h"
#include "sim/video/png.h"

namespace rehearse::sim {
namespace {

namespace fs = std::filesystem;

fs::path TestDir() {
  const fs::path dir = fs::path(::testing::TempDir()) / "video_writer_test" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Frame k: a grey level that ramps with k, and a white square whose x position moves.
Image TestFrame(int width, int height, int k) {
  const auto level = static_cast<uint8_t>(20 + (k * 7) % 200);
  Image image = Image::Filled(width, height, {level, level, level, 255});
  for (int y = 10; y < 40; ++y) {
    for (int x = 0; x < 30; ++x) image.SetPixel(4 * k + x, y, {255, 255, 255, 255});
  }
  return image;
}

AudioClip Tone(double seconds, int rate) {
  AudioClip clip;
  clip.sample_rate_hz = rate;
  clip.samples.resize(static_cast<size_t>(std::lround(seconds * rate)));
  for (size_t i = 0; i < clip.samples.size(); ++i) {
    clip.samples[i] = static_cast<int16_t>(
        8000 * std::sin(2 * std::numbers::pi * 440 * static_cast<double>(i) / rate));
  }
  return clip;
}

TEST(VideoWriterTest, WritesH264WithTheRightFramesSizeAndAudioDuration) {
  const fs::path path = TestDir() / "clip.mp4";
  VideoOptions options;
  options.width = 320;
  options.height = 240;
  options.fps = 25;
  options.audio = Tone(1.7, 22050);
  VideoWriter writer(path.string(), options);
  for (int k = 0; k < 50; ++k) writer.WriteFrame(TestFrame(320, 240, k));
  EXPECT_FALSE(fs::exists(path)) << "the video appears under its name only when finished";
  writer.Finish();
  EXPECT_EQ(writer.frames_written(), 50);
  ASSERT_TRUE(fs::exists(path));

  const MediaInfo info = ProbeMedia(path.string());
  EXPECT_EQ(info.video_codec, "h264");
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_EQ(info.video_frames, 50);
  EXPECT_NEAR(info.fps, 25.0, 1e-6);
  ASSERT_TRUE(info.has_audio);
  EXPECT_EQ(info.audio_codec, "aac");
  EXPECT_EQ(info.audio_sample_rate_hz, 22050);
  EXPECT_EQ(info.audio_channels, 1);
  // AAC works in 1024-sample frames: the last one is padded.
  EXPECT_NEAR(info.audio_duration_s, 1.7, 1024.0 / 22050 + 1e-3);
  // Nothing left beside it.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(path.parent_path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(VideoWriterTest, DecodedFramesMatchWhatWasWritten) {
  const fs::path path = TestDir() / "frames.mp4";
  VideoOptions options;
  options.width = 160;
  options.height = 120;
  options.fps = 30;
  {
    VideoWriter writer(path.string(), options);
    for (int k = 0; k < 12; ++k) writer.WriteFrame(TestFrame(160, 120, k));
    writer.Finish();
  }
  const std::vector<Image> frames = DecodeVideoFrames(path.string(), 100);
  ASSERT_EQ(frames.size(), 12u);
  EXPECT_FALSE(ProbeMedia(path.string()).has_audio);
  for (int k = 0; k < 12; ++k) {
    const Image expected = TestFrame(160, 120, k);
    // Lossy, but close: the grey level and where the square is.
    double error = 0;
    for (size_t i = 0; i < expected.rgba.size(); i += 4) {
      error += std::abs(expected.rgba[i] - frames[static_cast<size_t>(k)].rgba[i]);
    }
    EXPECT_LT(error / (160 * 120), 6.0) << "frame " << k;
    EXPECT_GT(frames[static_cast<size_t>(k)].Pixel(4 * k + 15, 25)[0], 230) << "frame " << k;
  }
}

TEST(VideoWriterTest, AudioLongerThanTheFramesIsKept) {
  const fs::path path = TestDir() / "long_audio.mp4";
  VideoOptions options;
  options.width = 64;
  options.height = 48;
  options.fps = 10;
  options.audio = Tone(2.0, 22050);
  VideoWriter writer(path.string(), options);
  for (int k = 0; k < 5; ++k) writer.WriteFrame(TestFrame(64, 48, k));
  writer.Finish();
  const MediaInfo info = ProbeMedia(path.string());
  EXPECT_EQ(info.video_frames, 5);
  EXPECT_NEAR(info.audio_duration_s, 2.0, 0.05);
}

TEST(VideoWriterTest, RatesAacDoesNotTakeAreResampled) {
  const fs::path path = TestDir() / "resampled.mp4";
  VideoOptions options;
  options.width = 64;
  options.height = 48;
  options.audio = Tone(1.0, 20000);
  VideoWriter writer(path.string(), options);
  for (int k = 0; k < 30; ++k) writer.WriteFrame(TestFrame(64, 48, k));
  writer.Finish();
  const MediaInfo info = ProbeMedia(path.string());
  EXPECT_EQ(info.audio_sample_rate_hz, 48000);
  EXPECT_NEAR(info.audio_duration_s, 1.0, 0.03);
}

TEST(VideoWriterTest, RefusesBadOptionsAndFrames) {
  const fs::path dir = TestDir();
  VideoOptions odd;
  odd.width = 641;
  EXPECT_THROW(VideoWriter((dir / "a.mp4").string(), odd), std::invalid_argument);
  VideoOptions zero_fps;
  zero_fps.fps = 0;
  EXPECT_THROW(VideoWriter((dir / "b.mp4").string(), zero_fps), std::invalid_argument);
  VideoOptions preset;
  preset.preset = "warp-speed";
  EXPECT_THROW(VideoWriter((dir / "c.mp4").string(), preset), std::invalid_argument);
  EXPECT_THROW(VideoWriter((dir / "missing" / "d.mp4").string(), VideoOptions{}),
               std::runtime_error);

  VideoOptions options;
  options.width = 64;
  options.height = 48;
  {
    VideoWriter writer((dir / "e.mp4").string(), options);
    EXPECT_THROW(writer.WriteFrame(TestFrame(32, 48, 0)), std::invalid_argument);
    writer.WriteFrame(TestFrame(64, 48, 0));
    // Destroyed without Finish: nothing is left behind.
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(PngTest, RoundTripsExactly) {
  const fs::path path = TestDir() / "still.png";
  Image image = TestFrame(97, 31, 3);
  image.SetPixel(5, 5, {1, 2, 3, 255});
  WritePng(image, path.string());
  std::ifstream file(path, std::ios::binary);
  char magic[8] = {};
  file.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  const Image back = ReadPng(path.string());
  EXPECT_EQ(back.width, 97);
  EXPECT_EQ(back.height, 31);
  EXPECT_EQ(back.Hash(), image.Hash());
  EXPECT_THROW(WritePng(Image{}, path.string()), std::invalid_argument);
  EXPECT_THROW(ReadPng((path.parent_path() / "none.png").string()), std::runtime_error);
}

}  // namespace
}  // namespace rehearse::sim
