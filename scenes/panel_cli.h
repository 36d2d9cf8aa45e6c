// rolldem-panel's command line, parsed and checked without building or running anything, so
// that a test can feed it anything. Each value passes a CLI11 validator (type and range); the
// relations between values are checked afterwards on the filled command. A configuration
// source (--config FILE, src/config_file.h) goes through both unchanged; --print-config ends
// the parse with exit code 0 and the effective configuration as the text.
#pragma once

#include <string>

#include "contact_flags.h"
#include "panel.h"
#include "scene_flags.h"
#include "scene_run.h"

namespace rolldem {

struct PanelCommand {
  PanelDef def;
  SceneRunOptions run;
  SceneRunFlags flags;  // as given (threads, skin, out, quality)
  std::string grains = "small", orientation = "columns", rolling = "C";  // as given
};

// Fills `command` from argv: the scene, its contact law (flags over the rolling case's
// Table I), the run options with their defaults, and run.parameters for run.json.
ParseOutcome parse_panel_command(int argc, const char* const* argv, PanelCommand& command);

// The checks that need the built panel or the file system: --until within the panel's height,
// and the --out folder created and writable.
ParseOutcome check_panel_setup(const PanelCommand& command, const Panel& panel);

}  // namespace rolldem
