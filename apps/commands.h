#pragma once

#include <CLI/CLI.hpp>

namespace rehearse::apps {

/// `rehearse info ROBOT.urdf`: the joint table, mass, height and what the loader defaulted.
void AddInfoCommand(CLI::App& app);

/// `rehearse validate FILES_OR_DIRS...`: the batch safety gate.
void AddValidateCommand(CLI::App& app);

/// `rehearse retarget INPUT -o OUT.csv`: human motion → robot joint trajectory.
void AddRetargetCommand(CLI::App& app);

/// `rehearse play MOTION --backend sim|udp://HOST:PORT`: gate, governor, player, summary.
void AddPlayCommand(CLI::App& app);

/// `rehearse emulate face|joints ...`: device emulators (the face board behind a pty, the
/// joint controller on UDP), one sub-subcommand each.
void AddEmulateCommand(CLI::App& app);

/// `rehearse emulate joints --listen HOST:PORT`: the joint-controller emulator, added to the
/// `emulate` subcommand.
void AddEmulateJointsCommand(CLI::App& emulate);

/// `rehearse face INPUT [-o servos.csv]`: blendshapes → bionic head servo trajectory.
void AddFaceCommand(CLI::App& app);

/// `rehearse clips [NAME -o OUT.csv]`: the built-in gesture clips.
void AddClipsCommand(CLI::App& app);

/// `rehearse scenario check FILES...`: loads scenarios and prints their timelines.
void AddScenarioCommand(CLI::App& app);
/// `rehearse render MOTION -o OUT.mp4`: a joint trajectory rendered to video (and stills).
void AddRenderCommand(CLI::App& app);

/// `rehearse run [SCENARIO.yaml] [-o OUTDIR]`: a scenario to video, report and played track.
void AddRunCommand(CLI::App& app);
/// Runs the subcommand chosen on the command line; returns the process exit code.
int RunSelected();

}  // namespace rehearse::apps
