// rolldem-study's subcommands (two-body, stability, scenes, ...): each *_command.cpp file in
// tools/study registers one with a static StudyCommandRegistration; study_main.cpp dispatches.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace rolldem {

struct StudyCommand {
  std::string name;     // the subcommand, e.g. "two-body"
  std::string summary;  // one line for rolldem-study --help
  // Runs the subcommand with its own arguments (argv[0] = "rolldem-study NAME"); returns the
  // exit code (0 done, 2 bad input, 3 a run went unstable where it must not, 4 output failed).
  std::function<int(int argc, char** argv)> run;
};

// All registered subcommands, in name order.
std::vector<StudyCommand>& study_commands();

struct StudyCommandRegistration {
  explicit StudyCommandRegistration(StudyCommand command);
};

}  // namespace rolldem
