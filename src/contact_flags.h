// Command-line flags shared by every executable: the contact law's parameters, with the same
// names as the struct fields (k_n -> --k-n) and their SI units in the help.
#pragma once

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "config_file.h"
#include "contact_law.h"
#include "grains.h"

namespace rolldem {

// Adds --normal-law --k-n --c-n --k-s --c-s --mu-s --k-r --c-r --mu-r --k-theta --c-theta
// --rolling-eccentricity --rolling-force, each checked to be finite and >= 0.
void add_contact_flags(CLI::App& app, ContactParams& params);

// A scene's own defaults with only the contact flags given on the command line applied on top
// (`parsed` is the struct add_contact_flags filled).
ContactParams apply_given_contact_flags(const CLI::App& app, const ContactParams& parsed,
                                        ContactParams base);

// Records the contact parameters a run uses as the effective values of the contact flags that
// were not given (the configuration then repeats the run whatever the scene's defaults).
void resolve_contact_flags(ConfigFile& config, const ContactParams& params);

// Adds --mass-model sphere|disk.
void add_mass_model_flag(CLI::App& app, MassModel& model);

// A validator: a finite number >= 0 (NaN and inf are refused).
CLI::Validator finite_non_negative();
// A validator: a finite number > 0.
CLI::Validator finite_positive();
// A validator: any finite number.
CLI::Validator finite_number();
// A validator: a finite number in [lo, hi].
CLI::Validator finite_in_range(double lo, double hi);
// A validator: a whole number in [0, 2^64) written in decimal digits (no sign).
CLI::Validator unsigned_integer();

// A flag taking one of the named choices (the first is the default), stored as its enum value.
template <typename Enum>
void add_choice_option(CLI::App& app, const std::string& flag, Enum& target,
                       std::vector<std::pair<std::string, Enum>> choices, const std::string& help) {
  std::vector<std::string> names;
  std::string listed, current;
  for (const auto& [name, value] : choices) {
    names.push_back(name);
    listed += (listed.empty() ? "" : ",") + name;
    if (value == target) current = name;
  }
  app.add_option_function<std::string>(
         flag,
         [&target, choices](const std::string& chosen) {
           for (const auto& [name, value] : choices)
             if (name == chosen) target = value;
         },
         help)
      ->check(CLI::IsMember(names).description(""))
      ->type_name("{" + listed + "}")
      ->default_str(current);
}

// What parsing a command line decided: go on (exit_code -1), or stop with exit code 0 and the
// help in `text` (--help), or with exit code 2 and the one-line error "PROGRAM: error: ..." in
// `text`. Nothing is printed, so that a parse can be tested in-process.
struct ParseOutcome {
  int exit_code = -1;
  std::string text;
  bool go_on() const { return exit_code < 0; }
};

ParseOutcome parse_command_line(CLI::App& app, int argc, const char* const* argv);
// The exit-2 outcome "PROGRAM: error: MESSAGE" (newlines folded: one line).
ParseOutcome input_error(const std::string& program, const std::string& message);
// Prints the outcome's text (help to stdout, an error to stderr); returns its exit code.
int report(const ParseOutcome& outcome);
// parse_command_line and report in one: -1 to go on, else the exit code (0 help, 2 bad input).
int parse_or_exit_code(CLI::App& app, int argc, const char* const* argv);

}  // namespace rolldem
