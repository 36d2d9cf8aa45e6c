#include "run_status.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "atomic_file.h"

namespace rolldem {

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string json_string(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      quoted += b;
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

// The number after "KEY": in a status.json this file wrote.
std::optional<double> json_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nullopt;
  const char* start = json.c_str() + at + key.size() + 3;
  char* end = nullptr;
  const double v = std::strtod(start, &end);
  if (end == start) return std::nullopt;
  return v;
}

}  // namespace

void write_run_status(const std::filesystem::path& folder, const RunStatus& status,
                      const std::vector<std::string>& command) {
  std::string args;
  for (const std::string& a : command) args += (args.empty() ? "" : ", ") + json_string(a);
  char head[128];
  std::snprintf(head, sizeof head, "{\"exit_code\": %d, \"wall_seconds\": %.3f,\n \"command\": [",
                status.exit_code, status.wall_seconds);
  write_file_atomically(folder / "status.json", head + args + "]}\n");
}

std::optional<RunStatus> read_run_status(const std::filesystem::path& folder) {
  const std::string json = read_text(folder / "status.json");
  const std::optional<double> code = json_number(json, "exit_code");
  const std::optional<double> wall = json_number(json, "wall_seconds");
  if (!code || !wall) return std::nullopt;
  return RunStatus{static_cast<int>(*code), *wall};
}

bool run_finished(const std::filesystem::path& folder, const std::string& config_toml) {
  const std::optional<RunStatus> status = read_run_status(folder);
  return status && status->exit_code == 0 && read_text(folder / "config.toml") == config_toml;
}

}  // namespace rolldem
