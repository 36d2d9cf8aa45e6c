// rolldem's plotting scripts (tools/*.py, matplotlib) run from the executables.
#pragma once

#include <string>
#include <vector>

namespace rolldem {

// Runs tools/SCRIPT with `arguments` under /usr/bin/python3 where it exists (the system Python
// carries matplotlib), else python3 from PATH. On failure prints
// "PROGRAM: warning: pictures not drawn (COMMAND failed)" and returns false.
bool run_plot_script(const std::string& script, const std::vector<std::string>& arguments,
                     const std::string& program);

}  // namespace rolldem
