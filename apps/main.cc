// The `rehearse` command line: parses arguments and hands each subcommand to its runner.
#include <cstdio>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Rehearse: a simulation-first testbed where a robot rehearses expressive behaviour "
      "before it performs."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rehearse 0.1.0");
  rehearse::apps::AddRunCommand(app);
  rehearse::apps::AddInfoCommand(app);
  rehearse::apps::AddValidateCommand(app);
  rehearse::apps::AddRetargetCommand(app);
  rehearse::apps::AddPlayCommand(app);
  rehearse::apps::AddEmulateCommand(app);
  rehearse::apps::AddFaceCommand(app);
  rehearse::apps::AddClipsCommand(app);
  rehearse::apps::AddScenarioCommand(app);
  rehearse::apps::AddRenderCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Usage errors exit with 2, as the README promises; --help and --version exit with 0.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return rehearse::apps::RunSelected();
}
