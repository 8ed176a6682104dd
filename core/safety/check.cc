#include "core/safety/check.h"

#include <algorithm>

namespace rehearse::core {

const Violation* Verdict::first_violation() const {
  for (const CheckOutcome& outcome : checks) {
    if (!outcome.violations.empty()) return &outcome.violations.front();
  }
  return nullptr;
}

ViolationCollector::ViolationCollector(std::string check, std::string unit)
    : check_(std::move(check)), unit_(std::move(unit)) {}

void ViolationCollector::Add(const std::string& subject, int frame, double time_s, double value,
                             double limit, double severity, const std::string& unit,
                             const std::string& what) {
  const std::string key = subject + '\n' + what;
  auto it = open_.find(key);
  if (it != open_.end() && it->second.violation.last_frame >= frame - 1) {
    Open& run = it->second;
    run.violation.last_frame = frame;
    if (severity > run.severity) {
      run.severity = severity;
      run.violation.frame = frame;
      run.violation.time_s = time_s;
      run.violation.value = value;
      run.violation.limit = limit;
    }
    return;
  }
  if (it != open_.end()) {
    done_.push_back(std::move(it->second.violation));
    open_.erase(it);
  }
  Open run;
  run.violation = Violation{
      check_, frame, time_s, frame, frame, subject, value, limit, unit.empty() ? unit_ : unit,
      what};
  run.severity = severity;
  open_.emplace(key, std::move(run));
}

std::vector<Violation> ViolationCollector::Finish() {
  for (auto& [key, run] : open_) done_.push_back(std::move(run.violation));
  open_.clear();
  std::sort(done_.begin(), done_.end(), [](const Violation& a, const Violation& b) {
    return a.first_frame != b.first_frame ? a.first_frame < b.first_frame : a.subject < b.subject;
  });
  return std::move(done_);
}

}  // namespace rehearse::core
