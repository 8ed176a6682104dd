#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/safety/gate.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// What happened to one motion file of a batch.
struct MotionReport {
  enum class Status { kPass, kFail, kError };
  std::string path;
  Status status = Status::kError;
  /// Why the file could not be checked (status kError): the reader's or binder's message.
  std::string error;
  int num_frames = 0;
  double duration_s = 0.0;
  bool has_base_trajectory = false;
  std::vector<std::string> missing_joints;
  std::vector<std::string> ignored_joints;
  /// Time to read (or convert) and bind the file (s).
  double load_seconds = 0.0;
  /// Set when a MotionConverter produced the trajectory: its one-line summary for tables, and
  /// its figures as JSON object text, written under `conversion_key` in the JSON report.
  std::string conversion_summary;
  std::string conversion_key;
  std::string conversion_json;
  Verdict verdict;
};

/// "pass", "fail" or "error".
std::string_view StatusName(MotionReport::Status status);

/// The result of a batch, motions in the order of the input list.
struct BatchReport {
  std::string robot_name;
  std::string robot_path;
  std::vector<std::string> check_names;
  std::vector<MotionReport> motions;
  double seconds = 0.0;
  int jobs = 1;

  int count(MotionReport::Status status) const;
  /// 0 when every motion passed, 1 when some motion failed a check, 2 when some input could
  /// not be checked (bad input outranks a failed check).
  int exit_code() const;
};

/// Expands files and directories into motion files: a directory contributes every file below
/// it whose extension (lower-cased, with the dot) is in `extensions`, sorted by path; a named
/// file is kept whatever its extension (the reader will refuse a wrong one). A path that does
/// not exist is kept too, so it is reported as an error in its place instead of silently
/// dropped.
std::vector<std::string> CollectMotionFiles(const std::vector<std::string>& files_or_dirs,
                                            const std::vector<std::string>& extensions = {".csv",
                                                                                          ".json"});

/// A trajectory made from a file the trajectory readers do not read (e.g. human motion,
/// retargeted), with figures for the report.
struct ConvertedMotion {
  JointTrajectory trajectory;
  /// One line for the batch table.
  std::string summary;
  /// JSON key and object text for the motion's entry in the JSON report.
  std::string report_key = "conversion";
  std::string report_json = "{}";
};

/// Called from worker threads, possibly concurrently, for every file: returns the converted
/// motion for a file it handles, std::nullopt for one the trajectory readers should read. A
/// throw marks that motion as an error (the message becomes its error) and the batch goes on.
using MotionConverter = std::function<std::optional<ConvertedMotion>(const std::string& path)>;

/// Called after each motion finishes, from worker threads but never concurrently.
using BatchProgress = std::function<void(int done, int total, const MotionReport& finished)>;

/// Reads (or converts, see MotionConverter), binds and gates every file on `jobs` threads
/// (≥ 1). A file that cannot be read, converted or bound becomes a kError report; the others
/// still run. Reports come back in input order and do not depend on `jobs`.
BatchReport RunBatch(const std::vector<std::string>& files, const RobotModel& model,
                     const Gate& gate, const BindOptions& bind_options, int jobs,
                     const BatchProgress& progress = {}, const MotionConverter& converter = {});

/// The report as JSON text (see README.md "Validation report").
std::string BatchReportToJson(const BatchReport& report);

}  // namespace rehearse::core
