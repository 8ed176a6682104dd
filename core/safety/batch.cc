#include "core/safety/batch.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>

namespace rehearse::core {
namespace fs = std::filesystem;
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool HasExtension(const fs::path& path, const std::vector<std::string>& extensions) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

MotionReport CheckOne(const std::string& path, const RobotModel& model, const Gate& gate,
                      const BindOptions& bind_options, const MotionConverter& converter) {
  MotionReport report;
  report.path = path;
  const auto start = std::chrono::steady_clock::now();
  BoundTrajectory bound;
  try {
    std::optional<ConvertedMotion> converted;
    if (converter) converted = converter(path);
    if (converted) {
      report.conversion_summary = converted->summary;
      report.conversion_key = converted->report_key;
      report.conversion_json = converted->report_json;
    }
    const JointTrajectory trajectory =
        converted ? std::move(converted->trajectory) : ReadTrajectory(path);
    bound = BindTrajectory(trajectory, model, bind_options);
  } catch (const std::exception& e) {
    report.status = MotionReport::Status::kError;
    report.error = e.what();
    return report;
  }
  report.load_seconds = SecondsSince(start);
  report.num_frames = bound.num_frames();
  report.duration_s = bound.times_s.back() - bound.times_s.front();
  report.has_base_trajectory = bound.base_poses.has_value();
  report.missing_joints = bound.missing_joints;
  report.ignored_joints = bound.ignored_joints;
  try {
    report.verdict = gate.Run(MotionInput{model, bound});
  } catch (const std::exception& e) {
    // A check that cannot run on this motion (e.g. a mesh it cannot read) marks this motion
    // only; the batch goes on.
    report.status = MotionReport::Status::kError;
    report.error = path + ": a check could not run: " + e.what();
    return report;
  }
  report.status = report.verdict.passed ? MotionReport::Status::kPass : MotionReport::Status::kFail;
  return report;
}

nlohmann::json ViolationToJson(const Violation& v) {
  return {{"check", v.check},
          {"subject", v.subject},
          {"frame", v.frame},
          {"time_s", v.time_s},
          {"first_frame", v.first_frame},
          {"last_frame", v.last_frame},
          {"value", v.value},
          {"limit", v.limit},
          {"unit", v.unit},
          {"what", v.what}};
}

}  // namespace

std::string_view StatusName(MotionReport::Status status) {
  switch (status) {
    case MotionReport::Status::kPass:
      return "pass";
    case MotionReport::Status::kFail:
      return "fail";
    case MotionReport::Status::kError:
      return "error";
  }
  return "?";
}

int BatchReport::count(MotionReport::Status status) const {
  return static_cast<int>(std::count_if(motions.begin(), motions.end(),
                                        [&](const MotionReport& m) { return m.status == status; }));
}

int BatchReport::exit_code() const {
  if (count(MotionReport::Status::kError) > 0) return 2;
  if (count(MotionReport::Status::kFail) > 0) return 1;
  return 0;
}

std::vector<std::string> CollectMotionFiles(const std::vector<std::string>& files_or_dirs,
                                            const std::vector<std::string>& extensions) {
  std::vector<std::string> files;
  for (const std::string& item : files_or_dirs) {
    std::error_code ec;
    if (!fs::is_directory(item, ec)) {
      files.push_back(item);
      continue;
    }
    std::vector<std::string> found;
    for (auto it = fs::recursive_directory_iterator(item, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file(ec) && HasExtension(it->path(), extensions)) {
        found.push_back(it->path().string());
      }
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

BatchReport RunBatch(const std::vector<std::string>& files, const RobotModel& model,
                     const Gate& gate, const BindOptions& bind_options, int jobs,
                     const BatchProgress& progress, const MotionConverter& converter) {
  const auto start = std::chrono::steady_clock::now();
  BatchReport batch;
  batch.robot_name = model.name();
  batch.robot_path = model.source_path();
  batch.check_names = gate.check_names();
  batch.jobs = std::max(1, jobs);
  batch.motions.resize(files.size());

  // Workers take the next file index; each result lands in its own slot, so the output order
  // (and content) is independent of the number of workers.
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  auto worker = [&] {
    for (size_t i = next++; i < files.size(); i = next++) {
      batch.motions[i] = CheckOne(files[i], model, gate, bind_options, converter);
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (progress) progress(done, static_cast<int>(files.size()), batch.motions[i]);
    }
  };
  const int threads =
      std::min<int>(batch.jobs, static_cast<int>(std::max<size_t>(1, files.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  batch.seconds = SecondsSince(start);
  return batch;
}

std::string BatchReportToJson(const BatchReport& report) {
  nlohmann::json motions = nlohmann::json::array();
  std::map<std::string, std::pair<int, int>> per_check;  // motions failed, violations
  for (const std::string& name : report.check_names) per_check[name] = {0, 0};
  for (const MotionReport& m : report.motions) {
    nlohmann::json entry = {{"path", m.path}, {"verdict", StatusName(m.status)}};
    if (!m.conversion_key.empty()) {
      entry[m.conversion_key] = nlohmann::json::parse(m.conversion_json, nullptr, false);
    }
    if (m.status == MotionReport::Status::kError) {
      entry["error"] = m.error;
      motions.push_back(std::move(entry));
      continue;
    }
    entry["frames"] = m.num_frames;
    entry["duration_s"] = m.duration_s;
    entry["base_trajectory"] = m.has_base_trajectory;
    entry["missing_joints"] = m.missing_joints;
    entry["ignored_joints"] = m.ignored_joints;
    nlohmann::json checks = nlohmann::json::array();
    nlohmann::json timings = {{"load_s", m.load_seconds}, {"gate_s", m.verdict.seconds}};
    for (const CheckOutcome& c : m.verdict.checks) {
      nlohmann::json violations = nlohmann::json::array();
      for (const Violation& v : c.violations) violations.push_back(ViolationToJson(v));
      checks.push_back({{"check", c.check},
                        {"passed", c.passed},
                        {"violations", std::move(violations)},
                        {"figures", c.figures},
                        {"notes", c.notes}});
      timings[c.check + "_s"] = c.seconds;
      auto& counts = per_check[c.check];
      counts.first += c.passed ? 0 : 1;
      counts.second += static_cast<int>(c.violations.size());
    }
    entry["checks"] = std::move(checks);
    entry["timings"] = std::move(timings);
    motions.push_back(std::move(entry));
  }
  nlohmann::json summary_checks = nlohmann::json::object();
  for (const auto& [name, counts] : per_check) {
    summary_checks[name] = {{"motions_failed", counts.first}, {"violations", counts.second}};
  }
  const nlohmann::json root = {
      {"robot", {{"name", report.robot_name}, {"path", report.robot_path}}},
      {"checks", report.check_names},
      {"summary",
       {{"motions", report.motions.size()},
        {"passed", report.count(MotionReport::Status::kPass)},
        {"failed", report.count(MotionReport::Status::kFail)},
        {"errors", report.count(MotionReport::Status::kError)},
        {"exit_code", report.exit_code()},
        {"jobs", report.jobs},
        {"seconds", report.seconds},
        {"per_check", std::move(summary_checks)}}},
      {"motions", std::move(motions)},
  };
  return root.dump(2) + "\n";
}

}  // namespace rehearse::core
