#include "core/safety/gate.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "core/safety/joint_checks.h"

namespace rehearse::core {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Gate::Gate(std::vector<std::unique_ptr<Check>> checks) : checks_(std::move(checks)) {
  std::stable_sort(checks_.begin(), checks_.end(),
                   [](const auto& a, const auto& b) { return a->cost() < b->cost(); });
}

Verdict Gate::Run(const MotionInput& input) const {
  // Wall-clock timings go into the report only; they never influence a verdict.
  const auto start = std::chrono::steady_clock::now();
  Verdict verdict;
  for (const auto& check : checks_) {
    const auto check_start = std::chrono::steady_clock::now();
    CheckOutcome outcome = check->Run(input);
    outcome.seconds = SecondsSince(check_start);
    verdict.passed = verdict.passed && outcome.passed;
    verdict.checks.push_back(std::move(outcome));
  }
  verdict.seconds = SecondsSince(start);
  return verdict;
}

std::vector<std::string> Gate::check_names() const {
  std::vector<std::string> names;
  for (const auto& check : checks_) names.emplace_back(check->name());
  return names;
}

std::vector<std::unique_ptr<Check>> MakeKinematicChecks(const SafetyConfig& config) {
  std::vector<std::unique_ptr<Check>> checks;
  checks.push_back(std::make_unique<JointPositionCheck>(config.joint_position));
  checks.push_back(std::make_unique<JointVelocityCheck>(config.joint_velocity));
  checks.push_back(std::make_unique<JointAccelerationCheck>(config.joint_acceleration));
  return checks;
}

std::vector<std::unique_ptr<Check>> SelectChecks(std::vector<std::unique_ptr<Check>> checks,
                                                 const std::vector<std::string>& names) {
  if (names.empty()) return checks;
  std::vector<std::unique_ptr<Check>> selected;
  for (const std::string& wanted : names) {
    auto it = std::find_if(checks.begin(), checks.end(),
                           [&](const auto& c) { return c && c->name() == wanted; });
    if (it == checks.end()) {
      std::string known;
      for (const auto& c : checks) {
        if (c) known += (known.empty() ? "" : ", ") + std::string(c->name());
      }
      for (const auto& c : selected) known += ", " + std::string(c->name());
      throw std::invalid_argument("--checks: unknown or repeated check '" + wanted +
                                  "' (known: " + known + ")");
    }
    selected.push_back(std::move(*it));
  }
  return selected;
}

}  // namespace rehearse::core
