#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/face/motion_templates.h"
#include "core/face/servo_map.h"
#include "core/face/servo_spec.h"
#include "core/robot/urdf_loader.h"

namespace rehearse::core {

/// The bundled head: URDF, servo spec, templates and the fitted map, loaded once per binary.
struct Head {
  std::shared_ptr<const RobotModel> model;
  ServoSpec spec;
  MotionTemplates templates;
  ServoMap map;
};

inline std::string HeadDir() { return std::string(REHEARSE_ASSET_DIR) + "/robots/bionic_head25"; }

inline const Head& BundledHead() {
  static const Head head = [] {
    Head h;
    h.model = LoadRobotModel(HeadDir() + "/bionic_head25.urdf").model;
    h.spec = LoadServoSpec(HeadDir() + "/servos.yaml", h.model.get());
    h.templates = LoadMotionTemplates(HeadDir() + "/templates.yaml", h.spec);
    h.map = FitServoMap(h.spec, h.templates);
    return h;
  }();
  return head;
}

/// The message of the std::runtime_error `action` throws; fails the test if none is thrown.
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

/// A directory of the test's own, removed afterwards.
class FaceFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("rehearse_face_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string PathOf(const std::string& name) const { return (dir_ / name).string(); }

  std::string WriteText(const std::string& name, const std::string& contents) const {
    std::ofstream(PathOf(name), std::ios::binary) << contents;
    return PathOf(name);
  }

  std::filesystem::path dir_;
};

}  // namespace rehearse::core
