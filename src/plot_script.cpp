#include "plot_script.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "shell_quote.h"

namespace rolldem {

bool run_plot_script(const std::string& script, const std::vector<std::string>& arguments,
                     const std::string& program) {
  const std::filesystem::path path = std::filesystem::path(ROLLDEM_TOOLS_DIR) / script;
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string command = python + " " + shell_quoted(path.string());
  for (const std::string& a : arguments) command.append(" ").append(shell_quoted(a));
  if (std::system(command.c_str()) == 0) return true;
  std::fprintf(stderr, "%s: warning: pictures not drawn (%s failed)\n", program.c_str(), command.c_str());
  return false;
}

}  // namespace rolldem
