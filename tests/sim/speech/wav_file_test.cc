#include "sim/speech/wav_file.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace rehearse::sim {
namespace {

namespace fs = std::filesystem;

fs::path TestDir() {
  const fs::path dir = fs::path(::testing::TempDir()) / "wav_file_test" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

uint32_t U32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<uint8_t>(s[at + i])) << (8 * i);
  return v;
}
uint16_t U16(const std::string& s, size_t at) {
  return static_cast<uint16_t>(static_cast<uint8_t>(s[at]) |
                               (static_cast<uint8_t>(s[at + 1]) << 8));
}

TEST(WavFileTest, HeaderIsCanonicalPcmMono16) {
  const std::vector<int16_t> samples = {0, 1, -1, 32767, -32768};
  const std::string bytes = EncodeWav(samples, 22050);
  ASSERT_EQ(bytes.size(), 44u + 10u);
  EXPECT_EQ(bytes.substr(0, 4), "RIFF");
  EXPECT_EQ(U32(bytes, 4), 36u + 10u);
  EXPECT_EQ(bytes.substr(8, 8), "WAVEfmt ");
  EXPECT_EQ(U32(bytes, 16), 16u);
  EXPECT_EQ(U16(bytes, 20), 1u);      // PCM
  EXPECT_EQ(U16(bytes, 22), 1u);      // channels
  EXPECT_EQ(U32(bytes, 24), 22050u);  // rate
  EXPECT_EQ(U32(bytes, 28), 44100u);  // byte rate
  EXPECT_EQ(U16(bytes, 32), 2u);      // block align
  EXPECT_EQ(U16(bytes, 34), 16u);     // bits
  EXPECT_EQ(bytes.substr(36, 4), "data");
  EXPECT_EQ(U32(bytes, 40), 10u);
  EXPECT_EQ(U16(bytes, 44 + 2 * 3), 32767u);
  EXPECT_EQ(U16(bytes, 44 + 2 * 4), 0x8000u);
}

TEST(WavFileTest, WriteAndReadBack) {
  const fs::path path = TestDir() / "speech.wav";
  std::vector<int16_t> samples(1001);
  for (size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<int16_t>(i * 37 - 16000);
  WriteWav(path.string(), samples, 16000);
  const WavAudio audio = ReadWav(path.string());
  EXPECT_EQ(audio.sample_rate_hz, 16000);
  EXPECT_EQ(audio.samples, samples);
  EXPECT_THROW(WriteWav(path.string(), samples, 0), std::invalid_argument);
}

TEST(WavFileTest, RefusesWhatIsNotMono16BitPcm) {
  const fs::path dir = TestDir();
  const auto write = [&](const std::string& name, std::string bytes) {
    const fs::path path = dir / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
  };
  const std::string good = EncodeWav({1, 2, 3, 4}, 8000);
  const auto expect_error = [](const std::string& path, const std::string& message) {
    try {
      ReadWav(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expect_error(write("text.wav", "hello world, not audio"), "RIFF/WAVE");
  std::string stereo = good;
  stereo[22] = 2;
  expect_error(write("stereo.wav", stereo), "expected 1 channel, found 2");
  std::string eight_bit = good;
  eight_bit[34] = 8;
  expect_error(write("8bit.wav", eight_bit), "expected 16 bits per sample, found 8");
  std::string float_format = good;
  float_format[20] = 3;
  expect_error(write("float.wav", float_format), "expected PCM (format 1), found format 3");
  expect_error(write("truncated.wav", good.substr(0, good.size() - 3)), "truncated");
  expect_error((dir / "absent.wav").string(), "cannot open");
  EXPECT_NO_THROW(ReadWav(write("good.wav", good)));
}

}  // namespace
}  // namespace rehearse::sim
