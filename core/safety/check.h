#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// One breach of a limit. Consecutive frames breaching the same limit on the same subject are
/// one violation: [first_frame, last_frame], with `frame`/`time_s`/`value` at the worst frame.
struct Violation {
  std::string check;
  /// Frame and time (s) of the worst value in the run.
  int frame = 0;
  double time_s = 0.0;
  /// First and last frame of the run of consecutive breaching frames.
  int first_frame = 0;
  int last_frame = 0;
  /// A joint name, a link pair "a|b", or a link name.
  std::string subject;
  /// The measured value and the limit it breached, in `unit`.
  double value = 0.0;
  double limit = 0.0;
  std::string unit;
  /// A few words on what the breach is, when the check has several kinds (e.g. "below the
  /// floor", "non-foot link touches the floor").
  std::string what;
};

/// What one check found for one motion.
struct CheckOutcome {
  std::string check;
  bool passed = true;
  std::vector<Violation> violations;
  /// Wall time the check took (s); reported, never part of the verdict.
  double seconds = 0.0;
  /// Named figures worth reporting even on a pass (e.g. "max_assist_force_n").
  std::map<std::string, double> figures;
  /// Remarks (e.g. saturated joints) that do not fail the check.
  std::vector<std::string> notes;
};

/// The gate's answer for one motion: pass only if every check that ran passed.
struct Verdict {
  bool passed = true;
  std::vector<CheckOutcome> checks;
  double seconds = 0.0;

  /// The first violation in check order, or nullptr on a pass.
  const Violation* first_violation() const;
};

/// Everything a check may look at: the robot and the bound motion. Frame rate comes from the
/// motion's own times.
struct MotionInput {
  const RobotModel& model;
  const BoundTrajectory& motion;
};

/// A safety check: a name, a cost rank (cheaper checks run first) and a pure function from a
/// motion to an outcome. Implementations hold their parameters and are safe to call from
/// several threads at once on different motions.
class Check {
 public:
  virtual ~Check() = default;
  /// Stable name used by --checks, reports and the config file (e.g. "joint_velocity").
  virtual std::string_view name() const = 0;
  /// Relative cost; the gate runs checks in increasing cost.
  virtual int cost() const = 0;
  /// Runs the check. Does not throw on a failing motion: failures are violations.
  virtual CheckOutcome Run(const MotionInput& input) const = 0;
};

/// Collects per-frame breaches into Violations, merging runs of consecutive frames per subject.
class ViolationCollector {
 public:
  ViolationCollector(std::string check, std::string unit);
  /// Records that `subject` breached `limit` with `value` at `frame` (time `time_s`); frames
  /// must not decrease per subject, and several records for one frame are one. `severity`
  /// orders values within a run (larger is worse), e.g. |value| − |limit|. `unit` overrides the
  /// collector's unit for this subject (e.g. "m" for a prismatic joint); `what` fills
  /// Violation::what. Runs are kept apart per (subject, what).
  void Add(const std::string& subject, int frame, double time_s, double value, double limit,
           double severity, const std::string& unit = {}, const std::string& what = {});
  /// The merged violations, sorted by first frame then subject.
  std::vector<Violation> Finish();

 private:
  struct Open {
    Violation violation;
    double severity = 0.0;
  };
  std::string check_;
  std::string unit_;
  std::map<std::string, Open> open_;
  std::vector<Violation> done_;
};

}  // namespace rehearse::core
