#include "core/robot/urdf_loader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot/kinematics.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

const std::string kTestdata = REHEARSE_TESTDATA_DIR;
const std::string kTwoLink = kTestdata + "/two_link.urdf";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Loads two_link.urdf with `from` replaced by `to` (which must occur) and returns the error.
std::string LoadError(const std::string& from, const std::string& to,
                      const UrdfLoadOptions& options = {}) {
  std::string xml = ReadText(kTwoLink);
  const size_t at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in two_link.urdf";
  if (at == std::string::npos) return {};
  xml.replace(at, from.size(), to);
  try {
    LoadRobotModelFromString(xml, kTestdata + "/broken.urdf", options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected the loader to refuse '" << to << "'";
  return {};
}

TEST(UrdfLoaderTest, LoadsLinksJointsAndLimitsInFileOrder) {
  const LoadedRobot loaded = LoadRobotModel(kTwoLink);
  const RobotModel& model = *loaded.model;
  EXPECT_EQ(model.name(), "two_link");
  ASSERT_EQ(model.links().size(), 6u);
  EXPECT_EQ(model.link(0).name, "base");
  EXPECT_EQ(model.position_names(),
            (std::vector<std::string>{"shoulder", "slider", "slider_mirror", "wrist"}));
  const Joint& shoulder = model.joint(model.FindJoint("shoulder"));
  EXPECT_EQ(shoulder.type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(shoulder.lower, -1.5);
  EXPECT_DOUBLE_EQ(shoulder.upper, 1.5);
  EXPECT_DOUBLE_EQ(shoulder.velocity_limit, 3.0);
  EXPECT_DOUBLE_EQ(shoulder.effort_limit, 20.0);
  EXPECT_FALSE(shoulder.velocity_defaulted);
  EXPECT_NEAR(model.total_mass_kg(), 3.5, 1e-12);
}

TEST(UrdfLoaderTest, ZeroVelocityAndEffortMeanNotGiven) {
  const LoadedRobot loaded = LoadRobotModel(kTwoLink);
  const Joint& slider = loaded.model->joint(loaded.model->FindJoint("slider"));
  EXPECT_TRUE(slider.velocity_defaulted);
  EXPECT_TRUE(slider.effort_defaulted);
  EXPECT_DOUBLE_EQ(slider.velocity_limit, LimitDefaults{}.prismatic_velocity_m_s);
  EXPECT_DOUBLE_EQ(slider.effort_limit, LimitDefaults{}.prismatic_effort_n);
  // The continuous wrist has no <limit> at all: both defaulted, position unbounded.
  const Joint& wrist = loaded.model->joint(loaded.model->FindJoint("wrist"));
  EXPECT_TRUE(std::isinf(wrist.lower) && std::isinf(wrist.upper));
  EXPECT_TRUE(wrist.velocity_defaulted);
  int slider_lines = 0;
  for (const std::string& line : loaded.report.defaulted) {
    if (line.rfind("slider:", 0) == 0) ++slider_lines;
  }
  EXPECT_EQ(slider_lines, 2) << "velocity and effort of 'slider' are reported";
}

TEST(UrdfLoaderTest, InertiaRotatedIntoLinkFrameAndAxisNormalised) {
  const LoadedRobot loaded = LoadRobotModel(kTwoLink);
  const Link& upper = loaded.model->link(loaded.model->FindLink("upper"));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Matrix3d I;
  I << 0.01, 0.001, 0, 0.001, 0.012, 0, 0, 0, 0.004;
  EXPECT_TRUE(upper.inertial.I_com_link.isApprox(R * I * R.transpose(), 1e-12));
  EXPECT_TRUE(upper.inertial.p_link_com.isApprox(Eigen::Vector3d(0, 0, 0.15)));
  const Joint& wrist = loaded.model->joint(loaded.model->FindJoint("wrist"));
  EXPECT_TRUE(wrist.axis.isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(UrdfLoaderTest, MimicJointFollowsItsSource) {
  const LoadedRobot loaded = LoadRobotModel(kTwoLink);
  const RobotModel& model = *loaded.model;
  const Joint& mirror = model.joint(model.FindJoint("slider_mirror"));
  ASSERT_TRUE(mirror.mimic.has_value());
  EXPECT_EQ(model.joint(mirror.mimic->source_joint).name, "slider");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_positions());
  q[model.FindPosition("slider")] = 0.03;
  model.EnforceMimic(&q);
  EXPECT_DOUBLE_EQ(q[model.FindPosition("slider_mirror")], 0.03);
}

TEST(UrdfLoaderTest, ResolvesPackageMeshesByParentSearchAndByMap) {
  const LoadedRobot searched = LoadRobotModel(kTwoLink);
  const Link& hand = searched.model->link(searched.model->FindLink("hand"));
  ASSERT_EQ(hand.collisions.size(), 1u);
  EXPECT_EQ(std::filesystem::path(hand.collisions[0].mesh_path),
            std::filesystem::path(kTestdata + "/test_meshes/meshes/cube.stl").lexically_normal());
  EXPECT_TRUE(hand.collisions[0].mesh_scale.isApprox(Eigen::Vector3d::Constant(0.1)));

  UrdfLoadOptions mapped;
  mapped.search_parent_folders = false;
  mapped.packages["test_meshes"] = kTestdata + "/test_meshes";
  EXPECT_NO_THROW(LoadRobotModel(kTwoLink, mapped));
}

TEST(UrdfLoaderTest, RelativeAndAbsoluteMeshPaths) {
  std::string xml = ReadText(kTwoLink);
  const std::string from = "package://test_meshes/meshes/cube.stl";
  std::string relative = xml;
  relative.replace(relative.find(from), from.size(), "test_meshes/meshes/cube.stl");
  EXPECT_NO_THROW(LoadRobotModelFromString(relative, kTestdata + "/in_memory.urdf"));
  std::string absolute = xml;
  absolute.replace(absolute.find(from), from.size(), kTestdata + "/test_meshes/meshes/cube.stl");
  EXPECT_NO_THROW(LoadRobotModelFromString(absolute, "/nowhere/in_memory.urdf"));
}

TEST(UrdfLoaderTest, RefusesNegativeMassNamingTheLink) {
  const std::string error = LoadError(R"(<mass value="1.0"/>)", R"(<mass value="-1.0"/>)");
  EXPECT_THAT(error, HasSubstr("broken.urdf:"));
  EXPECT_THAT(error, HasSubstr("<link name='upper'>"));
  EXPECT_THAT(error, HasSubstr("-1"));
}

TEST(UrdfLoaderTest, RefusesZeroMassOnMovingLink) {
  const std::string error = LoadError(R"(<mass value="0.3"/>)", R"(<mass value="0"/>)");
  EXPECT_THAT(error, HasSubstr("<link name='hand'>"));
  EXPECT_THAT(error, HasSubstr("mass must be > 0"));
}

TEST(UrdfLoaderTest, RefusesZeroAxis) {
  const std::string error = LoadError(R"(<axis xyz="0 1 0"/>)", R"(<axis xyz="0 0 0"/>)");
  EXPECT_THAT(error, HasSubstr("<joint name='shoulder'>"));
  EXPECT_THAT(error, HasSubstr("axis must be non-zero"));
}

TEST(UrdfLoaderTest, RefusesInvertedLimits) {
  const std::string error = LoadError(R"(lower="-1.5" upper="1.5")", R"(lower="1.5" upper="-1.5")");
  EXPECT_THAT(error, HasSubstr("<joint name='shoulder'>"));
  EXPECT_THAT(error, HasSubstr("lower must be <= upper"));
}

TEST(UrdfLoaderTest, RefusesNonPositiveDefiniteInertia) {
  const std::string error = LoadError(R"(ixx="0.01" ixy="0.001")", R"(ixx="-0.01" ixy="0.001")");
  EXPECT_THAT(error, HasSubstr("<link name='upper'>"));
  EXPECT_THAT(error, HasSubstr("positive definite"));
}

TEST(UrdfLoaderTest, RefusesInertiaBreakingTriangleInequality) {
  const std::string error =
      LoadError(R"(ixx="0.01" ixy="0.001" ixz="0" iyy="0.012" iyz="0" izz="0.004")",
                R"(ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05")");
  EXPECT_THAT(error, HasSubstr("<link name='upper'>"));
  EXPECT_THAT(error, HasSubstr("triangle inequality"));
}

TEST(UrdfLoaderTest, RefusesNaNAndInf) {
  // urdfdom itself refuses a NaN inside a vector and names the joint.
  EXPECT_THAT(LoadError(R"(<origin xyz="0 0 0.1" rpy="0 0 0"/>)",
                        R"(<origin xyz="0 nan 0.1" rpy="0 0 0"/>)"),
              HasSubstr("broken.urdf:9: <joint name='shoulder'>: urdfdom refused it"));
  // Scalars it lets through are ours to refuse.
  EXPECT_THAT(LoadError(R"(effort="20")", R"(effort="inf")"),
              HasSubstr("<joint name='shoulder'>: urdfdom refused it: effort value (inf)"));
  // urdfdom reads a NaN mass as 0, which the moving-mass rule then refuses.
  EXPECT_THAT(LoadError(R"(<mass value="1.0"/>)", R"(<mass value="nan"/>)"),
              HasSubstr("<link name='upper'>: mass must be > 0"));
}

TEST(UrdfLoaderTest, RefusesMissingMeshFile) {
  const std::string error = LoadError("meshes/cube.stl", "meshes/no_such_cube.stl");
  EXPECT_THAT(error, HasSubstr("<link name='hand'>"));
  EXPECT_THAT(error, HasSubstr("no_such_cube.stl"));
  EXPECT_THAT(error, HasSubstr("does not exist"));
}

TEST(UrdfLoaderTest, RefusesUnknownPackage) {
  const std::string error = LoadError("package://test_meshes/", "package://nowhere_pkg/");
  EXPECT_THAT(error, HasSubstr("unknown package 'nowhere_pkg'"));
  EXPECT_THAT(error, HasSubstr("--package nowhere_pkg=DIR"));
}

TEST(UrdfLoaderTest, RefusesMalformedXmlWithLine) {
  const std::string error = LoadError("<link name=\"tool_frame\"/>", "<link name=\"tool_frame\">");
  EXPECT_THAT(error, HasSubstr("broken.urdf:"));
  EXPECT_THAT(error, HasSubstr("malformed XML"));
}

TEST(UrdfLoaderTest, RefusesFloatingJoint) {
  const std::string error = LoadError(R"(<joint name="wrist" type="continuous">)",
                                      R"(<joint name="wrist" type="floating">)");
  EXPECT_THAT(error, HasSubstr("<joint name='wrist'>"));
  EXPECT_THAT(error, HasSubstr("joint type"));
}

TEST(UrdfLoaderTest, RefusesMimicOfUnknownJoint) {
  const std::string error =
      LoadError(R"(<mimic joint="slider")", R"(<mimic joint="no_such_joint")");
  EXPECT_THAT(error, HasSubstr("<joint name='slider_mirror'>"));
  EXPECT_THAT(error, HasSubstr("no_such_joint"));
}

TEST(UrdfLoaderTest, RefusesMissingFile) {
  try {
    LoadRobotModel(kTestdata + "/does_not_exist.urdf");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("does_not_exist.urdf: cannot open URDF (no such file)"));
  }
}

TEST(UrdfLoaderTest, ReadsMarkersFile) {
  const std::string dir = ::testing::TempDir() + "/markers_test";
  std::filesystem::create_directories(dir);
  const std::string markers = dir + "/markers.yaml";
  std::ofstream(markers) << "markers:\n  - name: tip\n    link: hand\n    position: [0, 0, 0.05]\n";
  UrdfLoadOptions options;
  options.markers_path = markers;
  const LoadedRobot loaded = LoadRobotModel(kTwoLink, options);
  ASSERT_EQ(loaded.model->markers().size(), 1u);
  const auto poses = ForwardKinematics(*loaded.model, Eigen::Isometry3d::Identity(),
                                       Eigen::VectorXd::Zero(loaded.model->num_positions()));
  EXPECT_TRUE(MarkerPosition(*loaded.model, poses, 0).isApprox(Eigen::Vector3d(0, 0, 0.45)));

  std::ofstream(markers) << "markers:\n  - name: tip\n    link: nowhere\n";
  try {
    LoadRobotModel(kTwoLink, options);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("markers.yaml:3: marker 'tip': unknown link 'nowhere'"));
  }
}

TEST(UrdfLoaderTest, ParsesPackageMapping) {
  EXPECT_EQ(ParsePackageMapping("h1_description=/data/h1"),
            (std::pair<std::string, std::string>{"h1_description", "/data/h1"}));
  EXPECT_THROW(ParsePackageMapping("no_equals"), std::invalid_argument);
  EXPECT_THROW(ParsePackageMapping("=dir"), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
