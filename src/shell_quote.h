// Words for a POSIX shell command line.
#pragma once

#include <string>

namespace rolldem {

// `text` in single quotes, its own single quotes escaped: the shell reads it back unchanged.
inline std::string shell_quoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace rolldem
