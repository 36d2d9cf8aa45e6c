#include "config_file.h"

#include <charconv>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

namespace rolldem {

std::string config_key(const std::string& flag) {
  std::string key = flag.substr(flag.find_first_not_of('-'));
  for (char& c : key)
    if (c == '-') c = '_';
  return key;
}

std::string flag_for_key(const std::string& key) {
  std::string flag = "--" + key;
  for (std::size_t i = 2; i < flag.size(); ++i)
    if (flag[i] == '_') flag[i] = '-';
  return flag;
}

std::string exact_number(double value) {
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

namespace {

// Where and what to write, not what is computed.
const char* const kOutputFlags[] = {"--out", "--no-pictures", "--restart", "--checkpoint-every"};

bool is_number(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return *end == '\0' && text.find_first_of("nN") == std::string::npos;  // no nan/inf words
}

std::string toml_value(const std::string& text) {
  if (is_number(text) || text == "true" || text == "false") return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

std::vector<std::string> config_keys(const CLI::App& app) {
  std::vector<std::string> keys;
  for (const CLI::Option* op : app.get_options())
    if (op->get_configurable() && !op->get_lnames().empty())
      keys.push_back(config_key(op->get_lnames().front()));
  return keys;
}

// CLI11's TOML reader, with rolldem's key names and every item checked against the app before
// CLI11 applies it, so that an error names the key as the file wrote it.
class KeyedToml : public CLI::ConfigTOML {
 public:
  explicit KeyedToml(CLI::App& app) : app_(app) {}

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    std::ostringstream text;
    text << input.rdbuf();
    refuse_repeated_keys(text.str());
    std::istringstream again(text.str());
    std::vector<CLI::ConfigItem> items = CLI::ConfigTOML::from_config(again);
    for (CLI::ConfigItem& item : items) {
      if (!item.parents.empty())
        fail("section [" + item.parents.front() + "]: a configuration has no sections (allowed: key = value lines)");
      const std::string key = item.name;
      CLI::Option* op = key.find('-') == std::string::npos ? app_.get_option_no_throw(flag_for_key(key)) : nullptr;
      if (op == nullptr) {
        std::string allowed;
        for (const std::string& k : config_keys(app_)) allowed += (allowed.empty() ? "" : ", ") + k;
        fail("unknown key " + key + " (allowed keys: " + allowed + ")");
      }
      if (!op->get_configurable())
        fail("key " + key + " is not part of a configuration (allowed: give " + flag_for_key(key) + " on the command line)");
      item.name = flag_for_key(key).substr(2);
      check_value(*op, key, item.inputs);
    }
    return items;
  }

 private:
  [[noreturn]] static void fail(const std::string& message) { throw CLI::ConfigError("--config: " + message); }

  // CLI11 joins a key's consecutive lines into one list; TOML forbids a key twice, and so do we.
  static void refuse_repeated_keys(const std::string& text) {
    std::set<std::string> seen;
    std::istringstream lines(text);
    bool in_array = false;  // inside a list that spans lines
    for (std::string line; std::getline(lines, line);) {
      line = CLI::detail::trim_copy(line);
      if (in_array) {
        in_array = line.empty() || line.back() != ']';
        continue;
      }
      if (line.empty() || line.front() == '#' || line.front() == ';' || line.front() == '[') continue;
      const std::size_t equals = line.find('=');
      const std::string key = CLI::detail::trim_copy(line.substr(0, equals));
      if (!seen.insert(key).second) fail("key " + key + " is given twice (allowed: once)");
      if (equals != std::string::npos) {
        const std::string value = CLI::detail::trim_copy(line.substr(equals + 1));
        in_array = !value.empty() && value.front() == '[' && value.back() != ']';
      }
    }
  }

  // Runs the option's own conversion and checks on the item, then forgets the result; CLI11
  // applies it afterwards unless the command line gave the flag (which wins).
  static void check_value(CLI::Option& op, const std::string& key, const std::vector<std::string>& inputs) {
    if (op.count() > 0) return;
    if (op.get_expected_min() == 0) {
      if (inputs.size() != 1 || (inputs[0] != "true" && inputs[0] != "false"))
        fail("key " + key + ": a flag (allowed: true or false)");
      return;
    }
    try {
      op.add_result(inputs);
      op.run_callback();
    } catch (const CLI::ParseError& e) {
      op.clear();
      std::string reason = e.what();
      const std::string prefix = flag_for_key(key) + ": ";
      if (reason.rfind(prefix, 0) == 0) reason.erase(0, prefix.size());
      fail("key " + key + ": " + reason);
    }
    op.clear();
  }

  CLI::App& app_;
};

}  // namespace

ConfigFile::ConfigFile(CLI::App& app) : app_(app) {
  app.set_config("--config", "",
                 "TOML file of key = value lines; a key is a flag without its dashes, '_' for '-' "
                 "(k_s = 1e8 sets --k-s); flags on the command line win");
  app.config_formatter(std::make_shared<KeyedToml>(app));
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_flag("--print-config", print_, "print the effective configuration (TOML, for --config) and exit")
      ->configurable(false);
  for (const char* flag : kOutputFlags)
    if (CLI::Option* op = app.get_option_no_throw(flag)) op->configurable(false);
}

void ConfigFile::resolve(const std::string& flag, double value) { resolved_[flag] = {exact_number(value)}; }

void ConfigFile::resolve(const std::string& flag, const std::vector<double>& values) {
  std::vector<std::string>& texts = resolved_[flag];
  texts.clear();
  for (double v : values) texts.push_back(exact_number(v));
}

void ConfigFile::resolve(const std::string& flag, const std::string& choice) { resolved_[flag] = {choice}; }

std::string ConfigFile::effective() const {
  std::string toml = "# " + app_.get_name() + " configuration; repeat the run with " + app_.get_name() +
                     " --config FILE\n";
  for (const CLI::Option* op : app_.get_options()) {
    if (!op->get_configurable() || op->get_lnames().empty()) continue;
    const std::string flag = "--" + op->get_lnames().front();
    std::vector<std::string> values;
    const auto resolved = resolved_.find(flag);
    if (op->get_expected_min() == 0) values = {op->count() > 0 && op->as<bool>() ? "true" : "false"};
    else if (op->count() > 0) values = op->results();
    else if (resolved != resolved_.end()) values = resolved->second;
    else if (!op->get_default_str().empty()) values = {op->get_default_str()};
    else continue;
    std::string value;
    for (const std::string& v : values) value += (value.empty() ? "" : ", ") + toml_value(v);
    if (op->get_items_expected_max() > 1) value = "[" + value + "]";
    toml += config_key(flag) + " = " + value + "\n";
  }
  return toml;
}

int ConfigFile::print_exit_code() const {
  if (!print_) return -1;
  std::cout << effective();
  return 0;
}

}  // namespace rolldem
