#pragma once

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "core/robot/robot_model.h"
#include "core/robot/urdf_loader.h"

namespace rehearse::sim::testing {

/// Folder of this test binary's data.
inline std::string TestData(const std::string& name) {
  return std::string(REHEARSE_TESTDATA_DIR) + "/" + name;
}

/// Path of the H1 URDF in the shared third-party data, or "" when that folder is absent.
inline std::string H1UrdfPath() {
  const std::filesystem::path path =
      std::filesystem::path(REHEARSE_SHARED_DATA_DIR) / "robots/unitree_h1/urdf/h1.urdf";
  return std::filesystem::exists(path) ? path.string() : std::string();
}

/// Loads H1 with its package mapped (call only when H1UrdfPath() is not empty).
inline core::LoadedRobot LoadH1() {
  core::UrdfLoadOptions options;
  options.packages["h1_description"] =
      (std::filesystem::path(REHEARSE_SHARED_DATA_DIR) / "robots/unitree_h1").string();
  return core::LoadRobotModel(H1UrdfPath(), options);
}

/// Path of the humanoid58 asset, or "" when it has not been authored yet.
inline std::string Humanoid58Path() {
  const std::filesystem::path path =
      std::filesystem::path(REHEARSE_ASSET_DIR) / "robots/humanoid58/humanoid58.urdf";
  return std::filesystem::exists(path) ? path.string() : std::string();
}

/// A configuration drawn uniformly within the joint limits (continuous joints: [-π, π]).
inline Eigen::VectorXd RandomConfiguration(const core::RobotModel& model, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::VectorXd lower = model.lower_limits();
  const Eigen::VectorXd upper = model.upper_limits();
  Eigen::VectorXd q(model.num_positions());
  for (int k = 0; k < q.size(); ++k) {
    const double lo = std::isfinite(lower[k]) ? lower[k] : -M_PI;
    const double hi = std::isfinite(upper[k]) ? upper[k] : M_PI;
    q[k] = lo + (hi - lo) * unit(*rng);
  }
  return q;
}

/// A pose with a uniformly random rotation and a translation in [-1, 1]³ m.
inline Eigen::Isometry3d RandomPose(std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  Eigen::Quaterniond rotation(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  rotation.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation.toRotationMatrix();
  X.translation() = Eigen::Vector3d(box(*rng), box(*rng), box(*rng));
  return X;
}

/// Rotation angle (rad) between two orientations.
inline double AngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

}  // namespace rehearse::sim::testing
