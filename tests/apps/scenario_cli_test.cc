// `rehearse clips` and `rehearse scenario check` as a user runs them, and the sampled clips
// through `rehearse validate`.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

struct CommandRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

CommandRun Rehearse(const std::string& arguments) {
  const std::string command =
      std::string(REHEARSE_BINARY_DIR) + "/bin/rehearse " + arguments + " 2>&1";
  CommandRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    run.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

const fs::path kRoot = fs::path(REHEARSE_ASSET_DIR).parent_path();

fs::path TestDir() {
  const fs::path dir = fs::path(::testing::TempDir()) / "scenario_cli_test" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ClipsCliTest, ListsEveryClipWithItsDuration) {
  const CommandRun run = Rehearse("clips --list");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  for (const char* name : {"wave", "nod", "head_shake", "point", "shrug", "thinking", "present",
                           "beat", "basketball", "bird_flight", "drums", "teapot", "idle"}) {
    EXPECT_THAT(run.output, HasSubstr(std::string(name) + " ")) << name;
  }
  EXPECT_THAT(run.output, HasSubstr("13 clip(s)"));
  EXPECT_THAT(Rehearse("clips").output, HasSubstr("13 clip(s)"));
}

TEST(ClipsCliTest, SampledClipsPassValidate) {
  const fs::path dir = TestDir();
  const CommandRun one = Rehearse("clips wave -o " + (dir / "wave.csv").string() + " --fps 30");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_THAT(one.output, HasSubstr("wave: 139 frames at 30 fps (4.60 s)"));
  const CommandRun all = Rehearse("clips --all -o " + (dir / "all").string());
  ASSERT_EQ(all.exit_code, 0) << all.output;
  const CommandRun validate = Rehearse("validate --no-progress " + (dir / "all").string() + " " +
                                       (dir / "wave.csv").string());
  EXPECT_EQ(validate.exit_code, 0) << validate.output;
  EXPECT_THAT(validate.output, HasSubstr("14 passed, 0 failed, 0 could not be checked"));
}

TEST(ClipsCliTest, ShowPrintsWhereTheHandsGo) {
  const CommandRun run = Rehearse("clips point --show");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("right_hand"), HasSubstr("1.000")));
}

TEST(ClipsCliTest, BadInputExitsWithTwo) {
  const CommandRun unknown = Rehearse("clips moonwalk -o x.csv");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.output, AllOf(HasSubstr("unknown clip 'moonwalk'"), HasSubstr("wave")));
  EXPECT_EQ(Rehearse("clips --all").exit_code, 2);
  EXPECT_EQ(Rehearse("clips wave --fps 0 -o x.csv").exit_code, 2);
  const CommandRun bad_dir =
      Rehearse("clips --clips-dir " + (kRoot / "tests/core/behaviour/testdata").string());
  EXPECT_EQ(bad_dir.exit_code, 2);
  EXPECT_THAT(bad_dir.output, HasSubstr("key '"));
}

TEST(ScenarioCliTest, ChecksTheDefaultScenarioAndPrintsItsTurns) {
  const fs::path dir = TestDir();
  const CommandRun run = Rehearse("scenario check " + (kRoot / "scenarios/default.yaml").string() +
                                  " --body-csv " + (dir / "body.csv").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("scenario default"), HasSubstr("condition DMVF"),
                                HasSubstr("clips wave@0 nod@3.9"), HasSubstr("timeline 10.00 s")));
  // The body track is a motion `validate` takes, and it passes.
  const CommandRun validate = Rehearse("validate --no-progress " + (dir / "body.csv").string());
  EXPECT_EQ(validate.exit_code, 0) << validate.output;
}

TEST(ScenarioCliTest, MalformedScenariosExitWithTwoNamingFileAndKey) {
  const fs::path data = kRoot / "tests/core/behaviour/testdata";
  const CommandRun unknown =
      Rehearse("scenario check " + (data / "scenario_unknown_key.yaml").string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.output, HasSubstr("scenario_unknown_key.yaml:4: key 'turns[0].gesture'"));
  const CommandRun condition =
      Rehearse("scenario check " + (data / "scenario_bad_condition.yaml").string());
  EXPECT_EQ(condition.exit_code, 2);
  EXPECT_THAT(condition.output, HasSubstr("key 'condition'"));
  // Check names are those of the gate.
  const CommandRun check =
      Rehearse("scenario check " + (data / "scenario_unknown_check.yaml").string());
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_THAT(check.output,
              AllOf(HasSubstr("unknown check 'teleport'"), HasSubstr("physics_replay")));
  EXPECT_EQ(Rehearse("scenario check").exit_code, 2);
  EXPECT_EQ(Rehearse("scenario").exit_code, 2);
}

}  // namespace
}  // namespace rehearse::apps
