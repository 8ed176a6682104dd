// End-to-end tests of `rehearse render`: the binary as a user runs it.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct CommandRun {
  int exit_code = -1;
  std::string output;
};

CommandRun Rehearse(const std::string& arguments) {
  const std::string command =
      std::string(REHEARSE_BINARY_DIR) + "/bin/rehearse " + arguments + " 2>&1";
  CommandRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string Motion() {
  return std::string(REHEARSE_ASSET_DIR) + "/motions/examples/fast_swing.csv";
}

std::string FileStart(const fs::path& path, size_t n) {
  std::ifstream file(path, std::ios::binary);
  std::string bytes(n, '\0');
  file.read(bytes.data(), static_cast<std::streamsize>(n));
  return bytes.substr(0, static_cast<size_t>(file.gcount()));
}

class RenderCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / "render_command_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

TEST_F(RenderCommandTest, RendersAVideoWithSpeechAndAStill) {
  const fs::path video = dir_ / "swing.mp4";
  const fs::path still = dir_ / "still.png";
  const fs::path wav = dir_ / "speech.wav";
  const CommandRun run =
      Rehearse("render " + Motion() + " -o " + video.string() +
               " --size 160x120 --fps 10 --say 'Hello there' --speech-wav " + wav.string() +
               " --still 0.5 " + still.string() + " --no-progress");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("160x120"));
  EXPECT_THAT(run.output, HasSubstr("frames at 10 fps"));
  EXPECT_THAT(run.output, HasSubstr("-> " + video.string()));
  EXPECT_EQ(FileStart(video, 8).substr(4, 4), "ftyp") << "an MP4 begins with its ftyp box";
  EXPECT_EQ(FileStart(still, 4).substr(1, 3), "PNG");
  EXPECT_EQ(FileStart(wav, 4), "RIFF");
  EXPECT_GT(fs::file_size(wav), 20000u) << "about a second of 22.05-kHz speech";
}

TEST_F(RenderCommandTest, RefusesBadFlagsWithExitCode2) {
  const std::string out = " -o " + (dir_ / "x.mp4").string();
  CommandRun run = Rehearse("render " + Motion() + out + " --size 641x480");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("--size"));
  run = Rehearse("render " + Motion() + out + " --size big");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("expected WIDTHxHEIGHT"));
  run = Rehearse("render " + Motion() + out + " --camera side");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("unknown camera preset 'side'"));
  run = Rehearse("render " + Motion());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("nothing to write"));
  run = Rehearse("render " + Motion() + " --still soon " + (dir_ / "s.png").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("--still: expected a time"));
  run = Rehearse("render " + (dir_ / "missing.csv").string() + out);
  EXPECT_EQ(run.exit_code, 2);
  run = Rehearse("render " + Motion() + out + " --voice no-such-voice --say hi");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("no voice 'no-such-voice'"));
  EXPECT_FALSE(fs::exists(dir_ / "x.mp4"));
}

TEST_F(RenderCommandTest, HelpDescribesTheCommand) {
  const CommandRun run = Rehearse("render --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.output, HasSubstr("--camera"));
  EXPECT_THAT(run.output, HasSubstr("--still"));
}

}  // namespace
}  // namespace rehearse::apps
