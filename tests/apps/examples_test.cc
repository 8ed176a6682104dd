// The bundled example motions do what README.md says: one passes, each other trips its check.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace rehearse::apps {
namespace {

namespace fs = std::filesystem;

TEST(ExamplesTest, EachExampleTripsExactlyItsChecks) {
  const std::map<std::string, std::set<std::string>> expected = {
      {"wave.csv", {}},
      {"squat.csv", {}},
      {"head_past_limit.csv", {"joint_position"}},
      {"fast_swing.csv", {"joint_velocity"}},
      {"elbow_jitter.csv", {"joint_acceleration"}},
      {"sunk_stance.csv", {"ground"}},
      {"lift_foot.csv", {"balance"}},
      {"arm_through_torso.csv", {"self_collision"}},
      {"fast_bow.csv", {"physics_replay"}},
      {"lean_topples.csv", {"balance", "physics_replay"}},
  };
  const std::string report = ::testing::TempDir() + "/examples_report.json";
  const std::string command = std::string(REHEARSE_BINARY_DIR) +
                              "/bin/rehearse validate --no-progress --report " + report +
                              " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << "some examples fail on purpose, none is bad input";

  std::ifstream in(report);
  const nlohmann::json json = nlohmann::json::parse(in);
  std::set<std::string> seen;
  for (const auto& motion : json["motions"]) {
    const std::string name = fs::path(motion["path"].get<std::string>()).filename().string();
    seen.insert(name);
    ASSERT_TRUE(expected.count(name)) << "unexpected example " << name;
    std::set<std::string> failed;
    for (const auto& check : motion["checks"]) {
      if (!check["passed"].get<bool>()) failed.insert(check["check"].get<std::string>());
    }
    EXPECT_EQ(failed, expected.at(name)) << name;
    EXPECT_EQ(motion["verdict"], failed.empty() ? "pass" : "fail") << name;
  }
  EXPECT_EQ(seen.size(), expected.size());
}

}  // namespace
}  // namespace rehearse::apps
