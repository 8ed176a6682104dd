#include "core/trajectory/joint_trajectory.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::string TestData(const std::string& name) {
  return std::string(REHEARSE_TESTDATA_DIR) + "/" + name;
}

// The message of the std::runtime_error that `action` throws; fails the test if none is thrown.
template <typename Action>
std::string ErrorOf(Action action) {
  try {
    action();
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected a std::runtime_error";
  return "";
}

// Tests that write files get a directory of their own, removed afterwards.
class TrajectoryFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("rehearse_trajectory_" + test + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string PathOf(const std::string& name) const { return (dir_ / name).string(); }

  std::string WriteText(const std::string& name, const std::string& contents) const {
    std::ofstream(PathOf(name), std::ios::binary) << contents;
    return PathOf(name);
  }

  std::vector<std::string> FilesInDir() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }

  std::filesystem::path dir_;
};

void ExpectSameMotion(const JointTrajectory& actual, const JointTrajectory& expected) {
  EXPECT_EQ(actual.times_s, expected.times_s);
  EXPECT_EQ(actual.joint_names, expected.joint_names);
  ASSERT_EQ(actual.positions.rows(), expected.positions.rows());
  ASSERT_EQ(actual.positions.cols(), expected.positions.cols());
  EXPECT_TRUE(actual.positions == expected.positions) << actual.positions << "\nvs\n"
                                                      << expected.positions;
  ASSERT_EQ(actual.base_poses.has_value(), expected.base_poses.has_value());
  if (!expected.base_poses) return;
  ASSERT_EQ(actual.base_poses->size(), expected.base_poses->size());
  for (size_t f = 0; f < expected.base_poses->size(); ++f) {
    EXPECT_TRUE((*actual.base_poses)[f].position_m == (*expected.base_poses)[f].position_m)
        << "frame " << f;
    EXPECT_TRUE((*actual.base_poses)[f].orientation.coeffs() ==
                (*expected.base_poses)[f].orientation.coeffs())
        << "frame " << f;
  }
}

// ---------------------------------------------------------------------------------------------
// Reading good files

TEST(ReadTrajectoryCsvTest, ReadsJointColumnsDespiteSpacesCommentsAndBlankLines) {
  const std::string path = TestData("good_no_base.csv");
  const JointTrajectory trajectory = ReadTrajectoryCsv(path);

  EXPECT_EQ(trajectory.source, path);
  EXPECT_THAT(trajectory.joint_names, ElementsAre("left_hip_joint", "left_knee_pitch_joint"));
  EXPECT_THAT(trajectory.times_s, ElementsAre(0.0, 0.05, 0.1));
  ASSERT_EQ(trajectory.positions.rows(), 3);
  ASSERT_EQ(trajectory.positions.cols(), 2);
  EXPECT_EQ(trajectory.positions(0, 0), 0.1);
  EXPECT_EQ(trajectory.positions(0, 1), -0.25);
  EXPECT_EQ(trajectory.positions(1, 0), 0.2);  // "+0.2"
  EXPECT_EQ(trajectory.positions(1, 1), -0.25);
  EXPECT_EQ(trajectory.positions(2, 1), 1e-3);
  EXPECT_FALSE(trajectory.base_poses.has_value());
  EXPECT_DOUBLE_EQ(trajectory.duration_s(), 0.1);
}

TEST(ReadTrajectoryCsvTest, ReadsBaseColumnsAnywhereAndNormalisesTheQuaternion) {
  const std::string path = TestData("good_base.csv");
  const JointTrajectory trajectory = ReadTrajectoryCsv(path);

  // The base columns sit between the joints; they do not become joints.
  EXPECT_THAT(trajectory.joint_names, ElementsAre("left_hip_joint", "left_knee_pitch_joint"));
  EXPECT_THAT(trajectory.joint_locations, ElementsAre(path + ":1:2", path + ":1:10"));
  EXPECT_EQ(trajectory.positions(1, 0), 0.2);
  EXPECT_EQ(trajectory.positions(1, 1), -0.3);
  ASSERT_TRUE(trajectory.base_poses.has_value());
  ASSERT_EQ(trajectory.base_poses->size(), 2u);
  const BasePose& pose = (*trajectory.base_poses)[1];
  EXPECT_TRUE(pose.position_m == Eigen::Vector3d(0.75, -0.25, 0.9));
  // (0, 0, 0, 2) in the file: a half turn about z once normalised.
  EXPECT_EQ(pose.orientation.w(), 0.0);
  EXPECT_EQ(pose.orientation.z(), 1.0);
  EXPECT_TRUE((*trajectory.base_poses)[0].orientation.coeffs() ==
              Eigen::Quaterniond::Identity().coeffs());
}

TEST(ReadTrajectoryJsonTest, ReadsTheSameMotionAsTheEquivalentCsv) {
  const JointTrajectory from_json = ReadTrajectoryJson(TestData("good.json"));
  ExpectSameMotion(from_json, ReadTrajectoryCsv(TestData("good_base.csv")));
  EXPECT_THAT(from_json.joint_locations, ElementsAre(TestData("good.json") + ": joints[0]",
                                                     TestData("good.json") + ": joints[1]"));
}

TEST_F(TrajectoryFileTest, AcceptsCrlfLineEndings) {
  const std::string path = WriteText("windows.csv", "time,a,b\r\n0,1,2\r\n0.1,3,4\r\n");
  const JointTrajectory trajectory = ReadTrajectoryCsv(path);
  EXPECT_THAT(trajectory.joint_names, ElementsAre("a", "b"));
  EXPECT_THAT(trajectory.times_s, ElementsAre(0.0, 0.1));
  EXPECT_EQ(trajectory.positions(1, 1), 4.0);
}

TEST_F(TrajectoryFileTest, PicksTheReaderByExtensionIgnoringCase) {
  std::filesystem::copy_file(TestData("good_base.csv"), PathOf("MOTION.CSV"));
  std::filesystem::copy_file(TestData("good.json"), PathOf("motion.Json"));
  const JointTrajectory expected = ReadTrajectoryCsv(TestData("good_base.csv"));
  ExpectSameMotion(ReadTrajectory(PathOf("MOTION.CSV")), expected);
  ExpectSameMotion(ReadTrajectory(PathOf("motion.Json")), expected);

  std::filesystem::copy_file(TestData("good_base.csv"), PathOf("motion.txt"));
  const std::string message = ErrorOf([&] { (void)ReadTrajectory(PathOf("motion.txt")); });
  EXPECT_THAT(message, HasSubstr("motion.txt: expected a motion file ending in .csv or .json"));
}

TEST(ReadTrajectoryTest, MissingFileIsRefusedNamingIt) {
  const std::string path = TestData("no_such_motion.csv");
  EXPECT_THAT(ErrorOf([&] { (void)ReadTrajectory(path); }),
              HasSubstr(path + ": cannot open: No such file or directory"));
}

// ---------------------------------------------------------------------------------------------
// Refusing malformed files: each must name the file, the place and what is wrong.

struct MalformedCase {
  const char* file;
  // Follows the file name: ":LINE:COLUMN: " for CSV, ": key: " for JSON.
  const char* location;
  const char* reason;
};

class MalformedTrajectoryTest : public ::testing::TestWithParam<MalformedCase> {};

// The file name without extension (a lambda here would shadow the macro's own `info`).
std::string CaseName(const ::testing::TestParamInfo<MalformedCase>& param_info) {
  const std::string file = param_info.param.file;
  return file.substr(0, file.find('.'));
}

TEST_P(MalformedTrajectoryTest, IsRefusedNamingFilePlaceAndReason) {
  const MalformedCase& c = GetParam();
  const std::string message = ErrorOf([&] { (void)ReadTrajectory(TestData(c.file)); });
  EXPECT_THAT(message, HasSubstr(std::string(c.file) + c.location));
  EXPECT_THAT(message, HasSubstr(c.reason));
}

INSTANTIATE_TEST_SUITE_P(
    Csv, MalformedTrajectoryTest,
    ::testing::Values(
        MalformedCase{"empty.csv", ":1:1: ",
                      "expected a header line 'time,<joint>,...', found an "
                      "empty file"},
        MalformedCase{"header_only.csv", ":2:1: ", "expected at least one frame after the header"},
        MalformedCase{"ragged_long.csv",
                      ":3:4: ", "expected 3 cells (one per header column), found 4"},
        MalformedCase{"ragged_short.csv",
                      ":3:3: ", "expected 3 cells (one per header column), found 2"},
        // Line 5 although comment and blank lines precede it.
        MalformedCase{"nan.csv", ":5:3: ",
                      "column 'left_knee_pitch_joint': expected a finite number, found 'nan'"},
        MalformedCase{"inf.csv",
                      ":3:2: ", "column 'left_hip_joint': expected a finite number, found '-inf'"},
        MalformedCase{"text_cell.csv",
                      ":3:3: ", "column 'left_knee_pitch_joint': expected a number, found 'abc'"},
        MalformedCase{"trailing_garbage.csv", ":2:3: ", "expected a number, found '0.5rad'"},
        MalformedCase{"non_increasing.csv",
                      ":4:1: ", "column 'time': expected a time after 0.1 s (line 3), found '0.1'"},
        MalformedCase{"duplicate_column.csv",
                      ":1:4: ", "expected each column once, found 'a' again (first at column 2)"},
        MalformedCase{"empty_column_name.csv", ":1:3: ", "expected a column name, found ''"},
        MalformedCase{"no_time_column.csv",
                      ":1:1: ", "expected the first column to be 'time', found 'frame'"},
        MalformedCase{"partial_base.csv", ":1:3: ",
                      "expected all 7 base columns (base_x, base_y, base_z, base_qw, base_qx, "
                      "base_qy, base_qz) or none, found only 'base_x', 'base_y', 'base_z' "
                      "(missing base_qw, base_qx, base_qy, base_qz)"},
        MalformedCase{"zero_quaternion.csv",
                      ":3:5: ", "expected a non-zero quaternion, found '0, 0, 0, 0'"}),
    CaseName);

INSTANTIATE_TEST_SUITE_P(
    Json, MalformedTrajectoryTest,
    ::testing::Values(
        // The stray ']' after "0.1," is byte 22.
        MalformedCase{"bad_json.json", ": byte 22: ", "invalid JSON: parse error at line 2"},
        MalformedCase{"json_number_overflow.json", ": ",
                      "invalid JSON: number overflow parsing '1e999'"},
        MalformedCase{"wrong_type.json", ": positions[1][1]: ", "expected a number, found \"abc\""},
        MalformedCase{"json_ragged.json",
                      ": positions[1]: ", "expected 2 numbers (one per joint), found 1"},
        MalformedCase{"json_missing_rows.json",
                      ": positions: ", "expected 3 rows (one per time), found 2"},
        MalformedCase{"json_non_increasing.json",
                      ": times[2]: ", "expected a time after 0.1 s (times[1]), found 0.05"},
        MalformedCase{"json_duplicate_joint.json", ": joints[2]: ",
                      "expected each joint once, found \"a\" again (first at joints[0])"},
        MalformedCase{"json_empty.json", ": times: ", "expected at least one frame, found []"},
        MalformedCase{"json_missing_key.json", ": ", "expected a key \"positions\", found none"},
        MalformedCase{"json_unknown_key.json", ": ",
                      "expected only the keys \"times\", \"joints\", \"positions\" and \"base\", "
                      "found \"bases\""},
        MalformedCase{"json_zero_quaternion.json", ": base[1]: ",
                      "expected a non-zero quaternion (qw, qx, qy, qz), found [0,0,0.9,0,0,0,0]"}),
    CaseName);

// ---------------------------------------------------------------------------------------------
// Writing

// Values whose shortest decimal form is long or unusual, so any lost digit shows.
JointTrajectory AwkwardTrajectory() {
  JointTrajectory trajectory;
  trajectory.times_s = {0.0, 0.1, 1.0 / 3.0, 1e6 + 0.001};
  trajectory.joint_names = {"left_hip_joint", "neck_yaw", "jaw"};
  trajectory.positions.resize(4, 3);
  trajectory.positions << std::numbers::pi, -0.0, 1e-300,  //
      2.0 / 3.0, 5e-324, -1.7976931348623157e308,          //
      0.1 + 0.2, -1e-7, 123456789.123456789,               //
      std::nextafter(1.0, 2.0), 0.0, -std::numbers::e;
  std::vector<BasePose>& poses = trajectory.base_poses.emplace();
  for (int f = 0; f < 4; ++f) {
    BasePose pose;
    pose.position_m = Eigen::Vector3d(0.1 * f, -1.0 / 7.0, 0.93);
    pose.orientation = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.7 * f + 0.1, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()));
    poses.push_back(pose);
  }
  // Unit length to rounding, yet normalising it again changes its last bits: the reader must
  // keep such a quaternion as written.
  poses[3].orientation = Eigen::Quaterniond(0.27231325574917797, 0.90340304492089218,
                                            -0.18238001869630049, 0.27648862173926836);
  return trajectory;
}

TEST_F(TrajectoryFileTest, CsvRoundTripIsExactAndLeavesNoTemporaryFile) {
  const JointTrajectory original = AwkwardTrajectory();
  const std::string path = WriteText("motion.csv", "an older file, replaced whole\n");
  WriteTrajectoryCsv(original, path);
  ExpectSameMotion(ReadTrajectoryCsv(path), original);
  EXPECT_THAT(FilesInDir(), ElementsAre("motion.csv"));
}

TEST_F(TrajectoryFileTest, JsonRoundTripIsExactAndLeavesNoTemporaryFile) {
  const JointTrajectory original = AwkwardTrajectory();
  const std::string path = PathOf("motion.json");
  WriteTrajectoryJson(original, path);
  ExpectSameMotion(ReadTrajectoryJson(path), original);
  EXPECT_THAT(FilesInDir(), ElementsAre("motion.json"));
}

TEST_F(TrajectoryFileTest, RoundTripWithoutBaseKeepsNoBase) {
  JointTrajectory original = AwkwardTrajectory();
  original.base_poses.reset();
  WriteTrajectoryCsv(original, PathOf("motion.csv"));
  WriteTrajectoryJson(original, PathOf("motion.json"));
  ExpectSameMotion(ReadTrajectory(PathOf("motion.csv")), original);
  ExpectSameMotion(ReadTrajectory(PathOf("motion.json")), original);
}

TEST_F(TrajectoryFileTest, WriteIntoMissingDirectoryNamesThePath) {
  const std::string path = PathOf("no_such_dir/motion.csv");
  EXPECT_THAT(ErrorOf([&] { WriteTrajectoryCsv(AwkwardTrajectory(), path); }),
              HasSubstr(path + ": cannot write"));
  EXPECT_THAT(ErrorOf([&] { WriteTrajectoryJson(AwkwardTrajectory(), path); }),
              HasSubstr(path + ": cannot write"));
}

TEST_F(TrajectoryFileTest, RefusesToWriteWhatCouldNotBeReadBack) {
  JointTrajectory with_nan = AwkwardTrajectory();
  with_nan.positions(2, 1) = std::numeric_limits<double>::quiet_NaN();
  JointTrajectory with_comma = AwkwardTrajectory();
  with_comma.joint_names[1] = "neck,yaw";
  const std::string path = PathOf("motion.csv");

  EXPECT_THAT(ErrorOf([&] { WriteTrajectoryCsv(with_nan, path); }),
              HasSubstr(path + ": cannot write trajectory: positions has a NaN"));
  EXPECT_THAT(ErrorOf([&] { WriteTrajectoryCsv(with_comma, path); }),
              HasSubstr("joint_names[1]: expected a joint name without commas"));
  EXPECT_THAT(FilesInDir(), IsEmpty());
}

// ---------------------------------------------------------------------------------------------
// Binding to a robot

// base ─j_rev (revolute)─▶ l_rev ─j_pris (prismatic, limits [0.1, 0.5])─▶ l_pris
//      ─j_fixed─▶ l_fixed       └─j_mimic (= 2·j_rev + 0.1)─▶ l_mimic
// q = (j_rev, j_pris, j_mimic); defaults (0, 0.1, 0.1).
RobotModel TinyRobot() {
  std::vector<Link> links(5);
  links[0].name = "base";
  links[0].child_joints = {0, 1};
  links[1].name = "l_rev";
  links[1].child_joints = {2, 3};
  links[2].name = "l_fixed";
  links[3].name = "l_pris";
  links[4].name = "l_mimic";
  for (int i = 1; i < 5; ++i) links[static_cast<size_t>(i)].parent_joint = i - 1;

  const auto make_joint = [](std::string name, JointType type, int parent, int child, int q_index,
                             double lower, double upper) {
    Joint joint;
    joint.name = std::move(name);
    joint.type = type;
    joint.parent_link = parent;
    joint.child_link = child;
    joint.q_index = q_index;
    joint.lower = lower;
    joint.upper = upper;
    joint.velocity_limit = 1.0;
    joint.effort_limit = 1.0;
    return joint;
  };
  std::vector<Joint> joints = {
      make_joint("j_rev", JointType::kRevolute, 0, 1, 0, -1.0, 1.0),
      make_joint("j_fixed", JointType::kFixed, 0, 2, -1, 0.0, 0.0),
      make_joint("j_pris", JointType::kPrismatic, 1, 3, 1, 0.1, 0.5),
      make_joint("j_mimic", JointType::kRevolute, 1, 4, 2, -3.0, 3.0),
  };
  joints[3].mimic = Mimic{.source_joint = 0, .multiplier = 2.0, .offset = 0.1};
  return RobotModel("tiny", "tiny.urdf", std::move(links), std::move(joints), {});
}

JointTrajectory InCode(std::vector<std::string> names, Eigen::MatrixXd positions) {
  JointTrajectory trajectory;
  trajectory.source = "motion.csv";
  trajectory.joint_names = std::move(names);
  for (Eigen::Index f = 0; f < positions.rows(); ++f) {
    trajectory.times_s.push_back(0.1 * static_cast<double>(f));
  }
  trajectory.positions = std::move(positions);
  return trajectory;
}

TEST(BindTrajectoryTest, PutsEachColumnAtItsCoordinateAndMimicsFollow) {
  Eigen::MatrixXd positions(2, 2);
  positions << 0.3, 0.5,  //
      0.4, -0.5;
  const JointTrajectory trajectory = InCode({"j_pris", "j_rev"}, positions);
  const BoundTrajectory bound = BindTrajectory(trajectory, TinyRobot());

  ASSERT_EQ(bound.q.rows(), 2);
  ASSERT_EQ(bound.q.cols(), 3);
  EXPECT_EQ(bound.q(0, 0), 0.5);
  EXPECT_EQ(bound.q(0, 1), 0.3);
  EXPECT_DOUBLE_EQ(bound.q(0, 2), 2.0 * 0.5 + 0.1);
  EXPECT_EQ(bound.q(1, 0), -0.5);
  EXPECT_EQ(bound.q(1, 1), 0.4);
  EXPECT_DOUBLE_EQ(bound.q(1, 2), 2.0 * -0.5 + 0.1);
  // A mimic the file leaves out is computed, not missing.
  EXPECT_THAT(bound.missing_joints, IsEmpty());
  EXPECT_THAT(bound.ignored_joints, IsEmpty());
  EXPECT_EQ(bound.times_s, trajectory.times_s);
  EXPECT_EQ(bound.source, "motion.csv");
}

TEST(BindTrajectoryTest, MimicGivenByTheFileKeepsTheFileValue) {
  Eigen::MatrixXd positions(1, 3);
  positions << 0.5, 0.2, -0.7;
  const BoundTrajectory bound =
      BindTrajectory(InCode({"j_rev", "j_pris", "j_mimic"}, positions), TinyRobot());
  EXPECT_EQ(bound.q(0, 2), -0.7);
}

TEST(BindTrajectoryTest, MissingJointIsHeldAtItsDefaultAndListed) {
  Eigen::MatrixXd positions(2, 1);
  positions << 0.5, 0.6;
  const BoundTrajectory bound = BindTrajectory(InCode({"j_rev"}, positions), TinyRobot());

  EXPECT_THAT(bound.missing_joints, ElementsAre("j_pris"));
  // 0 clamped into [0.1, 0.5].
  EXPECT_EQ(bound.q(0, 1), 0.1);
  EXPECT_EQ(bound.q(1, 1), 0.1);
  EXPECT_DOUBLE_EQ(bound.q(1, 2), 2.0 * 0.6 + 0.1);
}

TEST(BindTrajectoryTest, RequireAllJointsRefusesAMissingJoint) {
  Eigen::MatrixXd positions(1, 1);
  positions << 0.5;
  const JointTrajectory trajectory = InCode({"j_rev"}, positions);
  const std::string message =
      ErrorOf([&] { (void)BindTrajectory(trajectory, TinyRobot(), {.require_all_joints = true}); });
  EXPECT_THAT(message, HasSubstr("motion.csv: missing joints: j_pris (--require-all-joints"));
}

TEST(BindTrajectoryTest, RequireAllJointsDoesNotAskForMimicJoints) {
  Eigen::MatrixXd positions(1, 2);
  positions << 0.5, 0.2;
  const BoundTrajectory bound = BindTrajectory(InCode({"j_rev", "j_pris"}, positions), TinyRobot(),
                                               {.require_all_joints = true});
  EXPECT_DOUBLE_EQ(bound.q(0, 2), 1.1);
}

TEST(BindTrajectoryTest, UnknownJointIsRefusedAtItsCsvColumn) {
  const JointTrajectory trajectory = ReadTrajectory(TestData("bind_unknown.csv"));
  // Column 10: the base columns come before it in the header.
  EXPECT_THAT(ErrorOf([&] { (void)BindTrajectory(trajectory, TinyRobot()); }),
              HasSubstr("bind_unknown.csv:1:10: unknown joint 'elbow' (robot 'tiny' has no such "
                        "joint; --ignore-unknown-joints drops such columns)"));
}

TEST(BindTrajectoryTest, UnknownJointInJsonNamesItsKey) {
  const JointTrajectory trajectory = ReadTrajectory(TestData("bind_unknown.json"));
  EXPECT_THAT(ErrorOf([&] { (void)BindTrajectory(trajectory, TinyRobot()); }),
              HasSubstr("bind_unknown.json: joints[1]: unknown joint 'elbow'"));
}

TEST(BindTrajectoryTest, IgnoreUnknownJointsDropsAndReportsTheColumn) {
  const JointTrajectory trajectory = ReadTrajectory(TestData("bind_unknown.csv"));
  const BoundTrajectory bound =
      BindTrajectory(trajectory, TinyRobot(), {.ignore_unknown_joints = true});
  EXPECT_THAT(bound.ignored_joints, ElementsAre("elbow"));
  EXPECT_EQ(bound.q(0, 0), 0.1);
  ASSERT_TRUE(bound.base_poses.has_value());
  EXPECT_EQ((*bound.base_poses)[0].position_m.z(), 0.9);
}

TEST(BindTrajectoryTest, FixedJointColumnIsRefusedLikeAnUnknownOne) {
  const JointTrajectory trajectory = ReadTrajectory(TestData("bind_fixed.csv"));
  EXPECT_THAT(ErrorOf([&] { (void)BindTrajectory(trajectory, TinyRobot()); }),
              HasSubstr("bind_fixed.csv:1:2: joint 'j_fixed' is a fixed joint"));
  const BoundTrajectory bound =
      BindTrajectory(trajectory, TinyRobot(), {.ignore_unknown_joints = true});
  EXPECT_THAT(bound.ignored_joints, ElementsAre("j_fixed"));
  EXPECT_EQ(bound.q(0, 0), 0.1);
}

// ---------------------------------------------------------------------------------------------
// BasePose

TEST(BasePoseTest, ToIsometryRotatesThenTranslates) {
  BasePose pose;
  pose.position_m = Eigen::Vector3d(1.0, 2.0, 3.0);
  pose.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d p_world = pose.ToIsometry() * Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_TRUE(p_world.isApprox(Eigen::Vector3d(1.0, 3.0, 3.0), 1e-12)) << p_world.transpose();
}

}  // namespace
}  // namespace rehearse::core
