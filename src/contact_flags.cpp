#include "contact_flags.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

namespace rolldem {

namespace {

CLI::Validator number_check(const std::string& name, std::function<bool(double)> accept,
                            const std::string& allowed) {
  return CLI::Validator(
      [accept, allowed](std::string& text) -> std::string {
        std::size_t used = 0;
        double value;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          return "'" + text + "' is not a number (allowed: " + allowed + ")";
        }
        if (used != text.size()) return "'" + text + "' is not a number (allowed: " + allowed + ")";
        if (!accept(value)) return "value " + text + " is out of range (allowed: " + allowed + ")";
        return {};
      },
      allowed, name);
}

}  // namespace

CLI::Validator finite_non_negative() {
  return number_check("NONNEG", [](double v) { return std::isfinite(v) && v >= 0.0; },
                      "a finite number >= 0");
}
CLI::Validator finite_positive() {
  return number_check("POS", [](double v) { return std::isfinite(v) && v > 0.0; },
                      "a finite number > 0");
}
CLI::Validator finite_number() {
  return number_check("NUM", [](double v) { return std::isfinite(v); }, "a finite number");
}
CLI::Validator finite_in_range(double lo, double hi) {
  char allowed[96];
  std::snprintf(allowed, sizeof allowed, "a finite number in [%g, %g]", lo, hi);
  return number_check(
      "RANGE", [lo, hi](double v) { return std::isfinite(v) && v >= lo && v <= hi; }, allowed);
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (digits && (text.size() < 20 || (text.size() == 20 && text <= "18446744073709551615")))
          return {};
        return "'" + text + "' is not a whole number in [0, 18446744073709551615]";
      },
      "a whole number >= 0", "UINT");
}

namespace {

struct NumberFlag {
  const char* flag;
  double ContactParams::*field;
  const char* help;
};

constexpr NumberFlag kNumberFlags[] = {
    {"--k-n", &ContactParams::k_n, "normal stiffness k_N0, N/m (eqs. 34-35)"},
    {"--c-n", &ContactParams::c_n, "normal dashpot c_N, N s/m (eq. 34)"},
    {"--k-s", &ContactParams::k_s, "sliding spring k_s, N/m (eq. 20)"},
    {"--c-s", &ContactParams::c_s, "sliding dashpot c_s, N s/m (eq. 21)"},
    {"--mu-s", &ContactParams::mu_s, "sliding friction coefficient mu_s, - (eqs. 22, 27)"},
    {"--k-r", &ContactParams::k_r, "rolling-force spring k_r, N/m (eq. 20)"},
    {"--c-r", &ContactParams::c_r, "rolling-force dashpot c_r, N s/m (eq. 21)"},
    {"--mu-r", &ContactParams::mu_r, "rolling friction force coefficient mu_r, - (eq. 22)"},
    {"--k-theta", &ContactParams::k_theta, "rolling-moment spring k_theta, N m/rad (eq. 23)"},
    {"--c-theta", &ContactParams::c_theta, "rolling-moment dashpot c_theta, N m s/rad (eq. 24)"},
    {"--rolling-eccentricity", &ContactParams::rolling_eccentricity,
     "e = r mu_theta, cap of the rolling moment |M_r| <= e F_N, m (eq. 25)"},
};

const std::vector<std::pair<std::string, NormalLaw>> kNormalLaws{{"linear", NormalLaw::linear},
                                                                  {"exp", NormalLaw::exponential}};
const std::vector<std::pair<std::string, RollingForceMode>> kRollingForceModes{
    {"paper", RollingForceMode::paper}, {"torque", RollingForceMode::torque}};

template <typename Enum>
std::string choice_name(const std::vector<std::pair<std::string, Enum>>& choices, Enum value) {
  for (const auto& [name, v] : choices)
    if (v == value) return name;
  return {};
}

}  // namespace

void add_contact_flags(CLI::App& app, ContactParams& p) {
  add_choice_option(app, "--normal-law", p.normal_law, kNormalLaws,
                    "normal stiffness law: linear (k_N = k_n) or exp (k_N = k_n exp(u/(r_A+r_B)), "
                    "eq. 35)");
  for (const NumberFlag& f : kNumberFlags)
    app.add_option(f.flag, p.*f.field, f.help)->check(finite_non_negative())->capture_default_str();
  add_choice_option(app, "--rolling-force", p.rolling_force, kRollingForceModes,
                    "how the rolling force acts: paper (eq. 36 per grain; breaks momentum "
                    "conservation) or torque (equal and opposite torques only)");
}

ContactParams apply_given_contact_flags(const CLI::App& app, const ContactParams& parsed,
                                        ContactParams base) {
  for (const NumberFlag& f : kNumberFlags)
    if (app.count(f.flag) > 0) base.*f.field = parsed.*f.field;
  if (app.count("--normal-law") > 0) base.normal_law = parsed.normal_law;
  if (app.count("--rolling-force") > 0) base.rolling_force = parsed.rolling_force;
  return base;
}

void resolve_contact_flags(ConfigFile& config, const ContactParams& p) {
  for (const NumberFlag& f : kNumberFlags) config.resolve(f.flag, p.*f.field);
  config.resolve("--normal-law", choice_name(kNormalLaws, p.normal_law));
  config.resolve("--rolling-force", choice_name(kRollingForceModes, p.rolling_force));
}

void add_mass_model_flag(CLI::App& app, MassModel& model) {
  add_choice_option(app, "--mass-model", model,
                    {{"sphere", MassModel::sphere}, {"disk", MassModel::disk}},
                    "sphere: m = 4/3 pi r^3 rho, I = 2/5 m r^2; disk: m = rho pi r^2 t, "
                    "I = 1/2 m r^2");
}

ParseOutcome input_error(const std::string& program, const std::string& message) {
  std::string line = program + ": error: " + message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  return {2, line};
}

ParseOutcome parse_command_line(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    return {0, app.help()};
  } catch (const CLI::ParseError& e) {
    return input_error(app.get_name(), e.what());
  }
  return {};
}

int report(const ParseOutcome& outcome) {
  std::fputs(outcome.text.c_str(), outcome.exit_code == 0 ? stdout : stderr);
  if (outcome.exit_code != 0) std::fputc('\n', stderr);
  return outcome.exit_code;
}

int parse_or_exit_code(CLI::App& app, int argc, const char* const* argv) {
  const ParseOutcome outcome = parse_command_line(app, argc, argv);
  return outcome.go_on() ? -1 : report(outcome);
}

}  // namespace rolldem
