// Configuration files for the executables: `--config FILE` (TOML) sets any flag, flags given on
// the command line win, and `--print-config` prints the effective configuration in the same
// format. A key is its flag's long name without the dashes and with '_' for '-' (k_s sets
// --k-s), as in the structs and CSV columns. Where a run goes (--out) and whether it draws
// pictures (--no-pictures) are not part of a configuration: it says what is computed.
//
// Unknown keys, keys that are not part of a configuration, a key given twice, wrong types and
// values out of range are errors naming the key and what is allowed (a CLI::ConfigError, so
// parse_or_exit_code reports it on one line with exit code 2).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace rolldem {

// "--k-s" -> "k_s", and back.
std::string config_key(const std::string& flag);
std::string flag_for_key(const std::string& key);

// A number written so that reading it back gives the same double (shortest round trip).
std::string exact_number(double value);

class ConfigFile {
 public:
  // Adds --config FILE and --print-config to `app`. Call it after the app's other options.
  explicit ConfigFile(CLI::App& app);
  ConfigFile(const ConfigFile&) = delete;
  ConfigFile& operator=(const ConfigFile&) = delete;

  // The value the executable settled on for a flag that was not given (a default that depends
  // on other flags, such as the contact parameters of a rolling case). Given values are kept
  // as they were written.
  void resolve(const std::string& flag, double value);
  void resolve(const std::string& flag, const std::vector<double>& values);
  void resolve(const std::string& flag, const std::string& choice);

  // Every configurable option with a value (given, resolved, or its default), as TOML; an
  // option without any (a --dt derived at run time) is left out.
  std::string effective() const;

  // Call once every value is resolved: for --print-config prints effective() to stdout and
  // returns 0; otherwise returns -1 (the run goes on).
  int print_exit_code() const;
  bool printing() const { return print_; }  // --print-config was given

 private:
  CLI::App& app_;
  bool print_ = false;
  std::map<std::string, std::vector<std::string>> resolved_;  // flag -> value(s)
};

}  // namespace rolldem
