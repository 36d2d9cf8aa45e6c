// rolldem-pair's command line, parsed and checked without running anything, so that a test
// can feed it anything (the design of scenes/panel_cli.h: validators for each value, then the
// relations on the filled command).
#pragma once

#include <string>

#include "contact_flags.h"
#include "pair_lab.h"

namespace rolldem {

struct PairCommand {
  PairLabConfig lab;
  std::string dt_rule = "auto";  // auto | paper, when --dt is not given
  std::string out;               // CSV file; empty: standard output
  bool allow_unstable = false;   // accept a dt above the stability limit
  bool stability = false;        // print the stability estimate and exit
};

// Fills `command` from argv; with --dt-rule paper, lab.dt is eq. 38's.
ParseOutcome parse_pair_command(int argc, const char* const* argv, PairCommand& command);

// The checks that need the lab's stability estimate or the file system: dt within the stable
// limit (unless --allow-unstable), a number of steps and rows a run can hold, and --out's
// folder writable.
ParseOutcome check_pair_setup(const PairCommand& command, const PairLab& lab);

}  // namespace rolldem
