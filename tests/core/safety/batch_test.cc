#include "core/safety/batch.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "tests/core/safety/test_robot.h"

namespace rehearse::core {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class BatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: CTest runs tests of this fixture in parallel processes.
    dir_ = fs::path(::testing::TempDir()) / "batch_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "sub");
    // Within limits; past the hinge limit; malformed; in a subfolder, too fast.
    Write("a_ok.csv", "time,hinge,slide\n0,0,0.05\n0.1,0.1,0.05\n0.2,0.15,0.05\n");
    Write("b_limit.csv", "time,hinge,slide\n0,0.9,0.05\n0.1,1.1,0.05\n0.2,0.9,0.05\n");
    Write("c_broken.csv", "time,hinge,slide\n0,0,0.05\n0.1,oops,0.05\n");
    Write("sub/d_fast.csv", "time,hinge,slide\n0,0,0.05\n0.1,0.5,0.05\n0.2,0.6,0.05\n");
    Write("notes.txt", "not a motion");
  }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  Gate MakeGate() const { return Gate(MakeKinematicChecks(SafetyConfig{})); }

  fs::path dir_;
  std::shared_ptr<const RobotModel> robot_ = testing::MakeTwoJointRobot();
};

TEST_F(BatchTest, CollectsMotionFilesSortedAndKeepsMissingPaths) {
  const auto files = CollectMotionFiles({dir_.string(), (dir_ / "missing.csv").string()});
  ASSERT_EQ(files.size(), 5u);
  EXPECT_THAT(files[0], HasSubstr("a_ok.csv"));
  EXPECT_THAT(files[3], HasSubstr("sub/d_fast.csv"));
  EXPECT_THAT(files[4], HasSubstr("missing.csv"));
}

TEST_F(BatchTest, OneBadFileDoesNotStopTheOthers) {
  const Gate gate = MakeGate();
  const auto files = CollectMotionFiles({dir_.string()});
  const BatchReport report = RunBatch(files, *robot_, gate, {}, 2);
  ASSERT_EQ(report.motions.size(), 4u);
  EXPECT_EQ(report.motions[0].status, MotionReport::Status::kPass);
  EXPECT_EQ(report.motions[1].status, MotionReport::Status::kFail);
  EXPECT_EQ(report.motions[1].verdict.first_violation()->check, "joint_position");
  EXPECT_EQ(report.motions[2].status, MotionReport::Status::kError);
  EXPECT_THAT(report.motions[2].error, HasSubstr("c_broken.csv:3:2"));
  EXPECT_EQ(report.motions[3].status, MotionReport::Status::kFail);
  EXPECT_EQ(report.motions[3].verdict.first_violation()->check, "joint_velocity");
  EXPECT_EQ(report.exit_code(), 2) << "bad input outranks a failed check";
}

TEST_F(BatchTest, VerdictsDoNotDependOnJobs) {
  const Gate gate = MakeGate();
  const auto files = CollectMotionFiles({dir_.string()});
  auto strip_timings = [](BatchReport r) {
    r.seconds = 0;
    r.jobs = 0;
    for (MotionReport& m : r.motions) {
      m.load_seconds = 0;
      m.verdict.seconds = 0;
      for (CheckOutcome& c : m.verdict.checks) c.seconds = 0;
    }
    return BatchReportToJson(r);
  };
  const std::string one = strip_timings(RunBatch(files, *robot_, gate, {}, 1));
  EXPECT_EQ(one, strip_timings(RunBatch(files, *robot_, gate, {}, 2)));
  EXPECT_EQ(one, strip_timings(RunBatch(files, *robot_, gate, {}, 8)));
}

TEST_F(BatchTest, ReportJsonHasVerdictsViolationsAndCounts) {
  const Gate gate = MakeGate();
  const BatchReport report = RunBatch(CollectMotionFiles({dir_.string()}), *robot_, gate, {}, 1);
  const nlohmann::json json = nlohmann::json::parse(BatchReportToJson(report));
  EXPECT_EQ(json["summary"]["motions"], 4);
  EXPECT_EQ(json["summary"]["passed"], 1);
  EXPECT_EQ(json["summary"]["failed"], 2);
  EXPECT_EQ(json["summary"]["errors"], 1);
  EXPECT_EQ(json["summary"]["per_check"]["joint_position"]["motions_failed"], 1);
  const auto& limit = json["motions"][1];
  EXPECT_EQ(limit["verdict"], "fail");
  const auto& violation = limit["checks"][0]["violations"][0];
  EXPECT_EQ(violation["subject"], "hinge");
  EXPECT_EQ(violation["frame"], 1);
  EXPECT_DOUBLE_EQ(violation["value"].get<double>(), 1.1);
  EXPECT_DOUBLE_EQ(violation["limit"].get<double>(), 1.0);
  EXPECT_TRUE(limit["timings"].contains("joint_position_s"));
  EXPECT_THAT(json["motions"][2]["error"].get<std::string>(), HasSubstr("expected a number"));
}

TEST_F(BatchTest, ProgressIsReportedForEveryMotion) {
  const Gate gate = MakeGate();
  std::vector<int> seen;
  RunBatch(CollectMotionFiles({dir_.string()}), *robot_, gate, {}, 2,
           [&](int done, int total, const MotionReport&) {
             EXPECT_EQ(total, 4);
             seen.push_back(done);
           });
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4}));
}

TEST_F(BatchTest, AtomicWriteReplacesWholeFileAndLeavesNoTemp) {
  const std::string path = (dir_ / "report.json").string();
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second");
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".tmp.")));
  }
  EXPECT_THROW(WriteFileAtomically((dir_ / "no_dir" / "r.json").string(), "x"), std::runtime_error);
}

}  // namespace
}  // namespace rehearse::core
