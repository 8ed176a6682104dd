#include "apps/retarget_options.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/safety/joint_checks.h"

namespace rehearse::apps {

void RetargetFlags::Add(CLI::App* command, const std::string& prefix) {
  command->add_option("--retarget-config", retarget_config,
                      prefix + "retargeting YAML (default: retarget.yaml beside the URDF)");
  command->add_option("--joint-map", joint_map,
                      prefix +
                          "YAML map from key points to skeleton joints (default: the built-in "
                          "humanml3d or cmu map that fits)");
  command->add_option("--fps", fps, prefix + "output frame rate (default: the input's)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--npy-fps", npy_fps, prefix + "frame rate of an .npy input")
      ->default_val(20.0)
      ->check(CLI::PositiveNumber);
  command->add_option("--sample", sample, prefix + "sample of a (B, 22, 3, T) .npy batch")
      ->default_val(0)
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--bvh-scale", bvh_scale,
                   prefix + "metres per BVH unit (default: detected from the skeleton's height)")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--no-ga", no_ga,
                    prefix + "skip the genetic local search after the IK (retarget.yaml 'ga:')");
  command
      ->add_option("--speed-limit", speed_limit,
                   prefix +
                       "joint-speed pass: keep every joint within this fraction of its URDF "
                       "velocity limit (0: off)")
      ->default_val(0.95)
      ->check(CLI::Range(0.0, 1.0));
  command->add_option("--seed", seed,
                      prefix + "seed of the genetic local search (default: retarget.yaml 'seed:')");
}

core::RetargetConfig RetargetFlags::LoadConfig(const std::string& robot_path,
                                               const core::RobotModel& model) const {
  const std::string path =
      retarget_config.empty()
          ? (std::filesystem::path(robot_path).parent_path() / "retarget.yaml").string()
          : retarget_config;
  core::RetargetConfig config = core::LoadRetargetConfig(path, model);
  if (no_ga) config.ga.enabled = false;
  if (seed) config.seed = *seed;
  return config;
}

core::HumanMotion RetargetFlags::ReadMotion(const std::string& path) const {
  return core::ReadHumanMotion(path, npy_fps, sample, bvh_scale);
}

core::JointMap RetargetFlags::Map(const core::HumanMotion& motion) const {
  return joint_map.empty() ? core::DetectJointMap(motion.skeleton) : core::LoadJointMap(joint_map);
}

core::RetargetOptions RetargetFlags::Options(const core::RobotModel& model,
                                             const core::SafetyConfig& safety) const {
  core::RetargetOptions options;
  options.fps = fps;
  options.speed_limit_fraction = speed_limit;
  options.acceleration_limits = core::JointAccelerationLimits(safety.joint_acceleration, model);
  return options;
}

bool IsHumanMotionPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".npy" || ext == ".bvh";
}

}  // namespace rehearse::apps
