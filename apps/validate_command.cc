// `rehearse validate`: runs the safety gate over a batch of motion files.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "apps/commands.h"
#include "apps/retarget_options.h"
#include "apps/retarget_report.h"
#include "apps/robot_options.h"
#include "core/common/atomic_file.h"
#include "core/motion/retarget.h"
#include "core/safety/batch.h"
#include "core/safety/safety_config.h"
#include "sim/checks.h"

namespace rehearse::apps {
namespace {

struct ValidateArgs {
  std::vector<std::string> inputs;
  std::string robot = DefaultRobotPath();
  RobotFlags robot_flags;
  int jobs = 0;
  std::string report;
  std::vector<std::string> checks;
  std::string config;
  bool ignore_unknown_joints = false;
  bool require_all_joints = false;
  bool print_config = false;
  bool list_checks = false;
  bool no_progress = false;
  // Human motion inputs (.npy, .bvh): retargeted first, with the options of `rehearse retarget`.
  RetargetFlags retarget;
};

// Retargets a human motion file for the batch; other files are left to the trajectory readers.
core::MotionConverter HumanMotionConverter(const ValidateArgs& args, const core::RobotModel& model,
                                           std::shared_ptr<const core::RetargetConfig> config,
                                           core::RetargetOptions options) {
  return [&args, &model, config,
          options](const std::string& path) -> std::optional<core::ConvertedMotion> {
    if (!IsHumanMotionPath(path)) return std::nullopt;
    const core::HumanMotion motion = args.retarget.ReadMotion(path);
    const core::JointMap map = args.retarget.Map(motion);
    core::RetargetResult result = core::Retarget(motion, model, *config, map, options);
    nlohmann::json figures = RetargetFiguresJson(result);
    figures["joint_map"] = map.name;
    figures["input_frames"] = motion.num_frames();
    figures["input_fps"] = motion.fps;
    core::ConvertedMotion converted;
    converted.summary = "retargeted: " + RetargetSummary(result);
    converted.report_key = "retarget";
    converted.report_json = figures.dump();
    converted.trajectory = std::move(result.trajectory);
    return converted;
  };
}

std::string DefaultExamplesDir() { return std::string(REHEARSE_ASSET_DIR) + "/motions/examples"; }

std::string Shorten(const std::string& text, size_t width) {
  if (text.size() <= width) return text;
  return "..." + text.substr(text.size() - (width - 3));
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", v);
  return buffer;
}

// One line per motion: what failed first, when, and on what.
std::string FirstProblem(const core::MotionReport& m) {
  if (m.status == core::MotionReport::Status::kError) return m.error;
  const core::Violation* v = m.verdict.first_violation();
  if (v == nullptr) return "";
  int failed_checks = 0;
  for (const core::CheckOutcome& c : m.verdict.checks) failed_checks += c.passed ? 0 : 1;
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%s at %.2f s: %s%s%s %s %s (limit %s)%s", v->check.c_str(),
                v->time_s, v->subject.c_str(), v->what.empty() ? "" : " ", v->what.c_str(),
                Number(v->value).c_str(), v->unit.c_str(), Number(v->limit).c_str(),
                failed_checks > 1
                    ? (" +" + std::to_string(failed_checks - 1) + " more check(s)").c_str()
                    : "");
  return buffer;
}

void DrawProgress(int done, int total, const std::string& last) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::fprintf(stderr, "\r[%s%s] %d/%d %-40s",
               std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(kWidth - filled), '.').c_str(), done, total,
               Shorten(std::filesystem::path(last).filename().string(), 40).c_str());
  if (done == total) std::fprintf(stderr, "\r%*s\r", kWidth + 60, "");
  std::fflush(stderr);
}

int RunValidate(const ValidateArgs& args) {
  core::SafetyConfig config;
  if (!args.config.empty()) config = core::LoadSafetyConfig(args.config);
  if (args.print_config) {
    std::cout << core::SafetyConfigToYaml(config);
    return 0;
  }
  if (args.list_checks) {
    for (const std::string& name : sim::AllCheckNames()) std::cout << name << "\n";
    return 0;
  }
  const core::LoadedRobot loaded = args.robot_flags.Load(args.robot);
  const core::RobotModel& model = *loaded.model;
  try {
    sim::ValidateSafetyConfig(config, model);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error((args.config.empty() ? "safety config" : args.config) + ": " +
                             e.what());
  }
  // A fixed-base robot (root link `world`, e.g. the bionic head bolted to its mount) stands
  // on no floor: ground, balance and the floating-base physics replay do not apply.
  const bool fixed_base = IsFixedBase(model);
  const std::vector<std::string> check_names = ChecksForRobot(model, args.checks);
  const core::Gate gate(core::SelectChecks(sim::MakeAllChecks(config), check_names));

  const std::vector<std::string> inputs =
      args.inputs.empty() ? std::vector<std::string>{DefaultExamplesDir()} : args.inputs;
  const std::vector<std::string> files =
      core::CollectMotionFiles(inputs, {".csv", ".json", ".npy", ".bvh"});
  if (files.empty()) {
    std::cerr << "rehearse validate: no .csv, .json, .npy or .bvh motion files in the given "
                 "paths\n";
    return 2;
  }
  // The retargeting config is read once, and only when some input is human motion.
  core::MotionConverter converter;
  if (std::any_of(files.begin(), files.end(), IsHumanMotionPath)) {
    auto retarget =
        std::make_shared<core::RetargetConfig>(args.retarget.LoadConfig(args.robot, model));
    converter = HumanMotionConverter(args, model, retarget, args.retarget.Options(model, config));
  }
  const int jobs = args.jobs > 0
                       ? args.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  core::BindOptions bind;
  bind.ignore_unknown_joints = args.ignore_unknown_joints;
  bind.require_all_joints = args.require_all_joints;

  std::printf("robot %s (%d DoF), %zu motion(s), %d job(s), checks: ", model.name().c_str(),
              model.num_positions(), files.size(), jobs);
  const std::vector<std::string> names = gate.check_names();
  for (size_t i = 0; i < names.size(); ++i) std::printf("%s%s", i ? ", " : "", names[i].c_str());
  std::printf("\n");
  if (fixed_base) {
    std::printf(
        "fixed-base robot (root link 'world'): ground, balance and physics_replay skipped\n");
  }
  std::fflush(stdout);
  if (!loaded.report.defaulted.empty()) {
    std::printf("note: the URDF leaves %zu limit(s) unset; defaults applied (see rehearse info)\n",
                loaded.report.defaulted.size());
  }

  const bool show_progress = !args.no_progress && ::isatty(STDERR_FILENO) != 0;
  core::BatchProgress progress;
  if (show_progress) {
    progress = [](int done, int total, const core::MotionReport& m) {
      DrawProgress(done, total, m.path);
    };
    DrawProgress(0, static_cast<int>(files.size()), "");
  }
  const core::BatchReport report =
      core::RunBatch(files, model, gate, bind, jobs, progress, converter);

  std::printf("\n%-40s %-7s %8s  %s\n", "motion", "verdict", "gate s", "first violation");
  for (const core::MotionReport& m : report.motions) {
    std::printf("%-40s %-7s %8.3f  %s\n", Shorten(m.path, 40).c_str(),
                std::string(core::StatusName(m.status)).c_str(), m.verdict.seconds,
                FirstProblem(m).c_str());
    if (!m.conversion_summary.empty()) std::printf("    %s\n", m.conversion_summary.c_str());
  }
  std::printf("\n%d passed, %d failed, %d could not be checked (%.2f s)\n",
              report.count(core::MotionReport::Status::kPass),
              report.count(core::MotionReport::Status::kFail),
              report.count(core::MotionReport::Status::kError), report.seconds);
  if (!args.report.empty()) {
    core::WriteFileAtomically(args.report, core::BatchReportToJson(report));
    std::printf("report written to %s\n", args.report.c_str());
  }
  return report.exit_code();
}

}  // namespace

void AddValidateCommand(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* command = app.add_subcommand(
      "validate",
      "Check motions against the safety gate (joint limits, speed, acceleration, ground, balance, "
      "self-collision, physics replay). Exit code 0: all pass; 1: some motion failed a check; "
      "2: bad input or usage.");
  command->add_option("FILES_OR_DIRS", args->inputs,
                      "Motion files (.csv, .json; human motion .npy, .bvh is retargeted first) or "
                      "folders of them (default: the bundled examples in assets/motions/examples)");
  command->add_option("--robot", args->robot, "Robot URDF")->default_str(args->robot);
  args->robot_flags.Add(command);
  command->add_option("--jobs,-j", args->jobs, "Motions checked in parallel (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--report", args->report, "Write a JSON report here (atomically)");
  command->add_option("--checks", args->checks, "Only these checks (comma-separated, repeatable)")
      ->delimiter(',')
      ->allow_extra_args(false);
  command->add_option("--config", args->config,
                      "Safety parameters YAML overriding the defaults (see --print-config)");
  command->add_flag("--ignore-unknown-joints", args->ignore_unknown_joints,
                    "Drop motion columns naming joints the robot does not have");
  command->add_flag("--require-all-joints", args->require_all_joints,
                    "Refuse motions that leave a joint out (default: it holds its default)");
  command->add_flag("--print-config", args->print_config,
                    "Print the safety parameters in effect as YAML and exit");
  command->add_flag("--list-checks", args->list_checks, "Print the check names and exit");
  command->add_flag("--no-progress", args->no_progress, "Never draw the progress bar");
  // Human motion inputs.
  args->retarget.Add(command, "For .npy/.bvh inputs: ");
  command->callback([args] {
    SetSelected([args] { return ReportErrors([args] { return RunValidate(*args); }); });
  });
}

}  // namespace rehearse::apps
