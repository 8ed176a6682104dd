#pragma once

#include <CLI/CLI.hpp>

namespace rehearse::apps {

/// `rehearse info ROBOT.urdf`: the joint table, mass, height and what the loader defaulted.
void AddInfoCommand(CLI::App& app);

/// `rehearse validate FILES_OR_DIRS...`: the batch safety gate.
void AddValidateCommand(CLI::App& app);

/// `rehearse retarget INPUT -o OUT.csv`: human motion → robot joint trajectory.
void AddRetargetCommand(CLI::App& app);

/// `rehearse render MOTION -o OUT.mp4`: a joint trajectory rendered to video (and stills).
void AddRenderCommand(CLI::App& app);

/// Runs the subcommand chosen on the command line; returns the process exit code.
int RunSelected();

}  // namespace rehearse::apps
