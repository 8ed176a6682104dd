// `rehearse scenario check`: loads scenario files, builds their timelines from speech-length
// estimates and prints the turns.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/robot_options.h"
#include "core/behaviour/scenario.h"
#include "core/behaviour/timeline.h"
#include "core/robot/urdf_loader.h"
#include "sim/checks.h"

namespace rehearse::apps {
namespace {

struct ScenarioArgs {
  std::vector<std::string> files;
  std::string body_csv;
};

std::string Clip(const std::string& text, size_t width) {
  if (text.size() <= width) return text;
  return text.substr(0, width - 3) + "...";
}

void PrintTimeline(const core::Scenario& s, const core::Timeline& t) {
  std::string robots;
  for (const std::string& r : s.robots) robots += (robots.empty() ? "" : " + ") + r;
  std::printf("scenario %s (%s)\n", s.name.c_str(), s.path.c_str());
  if (!s.description.empty()) std::printf("  %s\n", s.description.c_str());
  std::printf(
      "  robots %s, condition %s, seed %llu, camera %s, %dx%d, control %g Hz, "
      "render %g fps\n",
      robots.c_str(), std::string(core::FeedbackConditionName(s.condition)).c_str(),
      static_cast<unsigned long long>(s.random_seed),
      std::string(core::CameraPresetName(s.camera.preset)).c_str(), s.width, s.height, s.control_hz,
      s.render_fps);
  std::printf("  checks %s, on violation %s, output %s\n",
              s.checks.empty() ? "all" : std::to_string(s.checks.size()).c_str(),
              s.on_violation == core::OnViolation::kSkip ? "skip" : "render_with_violations",
              s.output_dir.c_str());
  std::printf("  %-4s %7s %7s %7s %7s %7s  %-28s %s\n", "turn", "start s", "T_i s", "user s",
              "speech", "motion", "motion source", "robot says");
  for (const core::TimelineTurn& turn : t.turns) {
    std::printf("  %-4d %7.2f %7.2f %7.2f %7.2f %7.2f  %-28s %s\n", turn.index, turn.start_s,
                turn.duration_s(), turn.user_s, turn.speech_s, turn.motion_s,
                Clip(turn.motion_source, 28).c_str(), Clip(turn.speech_text, 48).c_str());
  }
  std::printf(
      "  timeline %.2f s, %d body frames, %zu speech segment(s), %zu face cue(s), "
      "%zu event(s) (speech lengths estimated)\n",
      t.duration_s, t.body.num_frames(), t.speech.size(), t.face_cues.size(), t.events.size());
  for (const std::string& note : t.notes) std::printf("  note: %s\n", note.c_str());
}

int RunCheck(const ScenarioArgs& args) {
  core::ScenarioLoadOptions options;
  options.known_checks = sim::AllCheckNames();
  if (!args.body_csv.empty() && args.files.size() != 1) {
    std::cerr << "rehearse scenario check: --body-csv takes exactly one scenario\n";
    return 2;
  }
  for (const std::string& file : args.files) {
    const core::Scenario scenario = core::LoadScenario(file, options);
    const core::Timeline timeline = core::BuildTimeline(scenario, {});
    PrintTimeline(scenario, timeline);
    if (!args.body_csv.empty()) {
      core::WriteTrajectoryCsv(timeline.body, args.body_csv);
      std::printf("body track written to %s\n", args.body_csv.c_str());
    }
  }
  return 0;
}

}  // namespace

void AddScenarioCommand(CLI::App& app) {
  auto args = std::make_shared<ScenarioArgs>();
  CLI::App* command =
      app.add_subcommand("scenario", "Work with scenario files (scenarios/*.yaml).");
  command->require_subcommand(1);
  CLI::App* check = command->add_subcommand(
      "check",
      "Load scenario files (the schema is in scenarios/README.md), build each timeline with "
      "estimated speech lengths and print its turns. Exit code 0: all fine; 2: a file is "
      "refused (the message names the file, line and key).");
  check->add_option("FILES", args->files, "Scenario files")->required();
  check->add_option("--body-csv", args->body_csv,
                    "Write the timeline's body track (one scenario) as a motion CSV");
  check->callback(
      [args] { SetSelected([args] { return ReportErrors([args] { return RunCheck(*args); }); }); });
}

}  // namespace rehearse::apps
