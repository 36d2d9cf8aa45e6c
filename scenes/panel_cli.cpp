#include "panel_cli.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "atomic_file.h"
#include "config_file.h"
#include "quality_presets.h"
#include "scene_flags.h"

namespace rolldem {

namespace {

constexpr const char* kProgram = "rolldem-panel";

std::string json_text(const std::string& s) { return "\"" + s + "\""; }

std::vector<std::pair<std::string, std::string>> scene_parameters(const PanelCommand& c) {
  const ContactParams& p = c.def.contact;
  std::vector<std::pair<std::string, std::string>> out = {
      {"grains", json_text(c.grains)},
      {"orientation", json_text(c.orientation)},
      {"rolling", json_text(c.rolling)},
      {"normal_law", json_text(p.normal_law == NormalLaw::linear ? "linear" : "exp")}};
  for (const auto& [name, value] :
       {std::pair{"k_n", p.k_n}, {"c_n", p.c_n}, {"k_s", p.k_s}, {"c_s", p.c_s}, {"mu_s", p.mu_s},
        {"k_r", p.k_r}, {"c_r", p.c_r}, {"mu_r", p.mu_r}, {"k_theta", p.k_theta},
        {"c_theta", p.c_theta}, {"rolling_eccentricity", p.rolling_eccentricity}})
    out.emplace_back(name, exact_number(value));
  out.emplace_back("rolling_force",
                   json_text(p.rolling_force == RollingForceMode::paper ? "paper" : "torque"));
  out.emplace_back("plate_mu", exact_number(c.def.plate_mu));
  out.emplace_back("rate", exact_number(c.def.rate));
  out.emplace_back("seed", std::to_string(c.def.seed));
  return out;
}

}  // namespace

ParseOutcome parse_panel_command(int argc, const char* const* argv, PanelCommand& c) {
  CLI::App app{"rolldem-panel: uniaxial compression of a granular panel between rigid plates "
               "(Li, Chu & Feng 2005, section 6.1). SI units. Exit codes: 0 done, 2 bad input, "
               "3 unstable, 4 an output could not be written, 130/143 stopped by SIGINT/SIGTERM "
               "(checkpoint written).",
               kProgram};
  PanelDef& def = c.def;
  SceneRunOptions& run = c.run;
  app.add_option("--grains", c.grains,
                 "small (S.G., 4950 grains r = 5 mm), large (L.G., 1225 grains r = 10 mm) or random "
                 "(R.G., 3679 grains r = 4.35/5.8/7.25 mm, 80 x 60 cm, packed from --seed)")
      ->check(CLI::IsMember({"small", "large", "random"}))->capture_default_str();
  app.add_option("--seed", def.seed, "seed of the R.G. packing")->check(unsigned_integer())->capture_default_str();
  app.add_option("--orientation", c.orientation,
                 "close-packed lines vertical (columns, 86.7 cm wide x 50 cm tall) or horizontal (rows)")
      ->check(CLI::IsMember({"columns", "rows"}))->capture_default_str();
  app.add_option("--rolling", c.rolling, "the paper's rolling case: none, A, B or C")
      ->check(CLI::IsMember({"none", "A", "B", "C"}))->capture_default_str();
  ContactParams parsed = def.contact;
  add_contact_flags(app, parsed);
  app.add_option("--plate-mu", def.plate_mu, "sliding coefficient of the boundary grains on the plates, -")
      ->check(finite_non_negative())->capture_default_str();
  app.add_option("--rate", def.rate, "speed of the top plate, m/s")
      ->check(finite_in_range(1e-6, 100.0))->capture_default_str();
  SceneRunFlags& flags = c.flags;
  add_scene_run_flags(app, run, flags, "the top plate", "out/panel-<grains>-<rolling>",
                      panel_quality_presets());
  ConfigFile config(app);
  if (ParseOutcome parsed_line = parse_command_line(app, argc, argv); !parsed_line.go_on())
    return parsed_line;

  def.grains = c.grains == "large"    ? PanelGrains::large
               : c.grains == "random" ? PanelGrains::random
                                      : PanelGrains::small;
  if (def.grains == PanelGrains::random && c.orientation == "rows")
    return input_error(kProgram, "--orientation: rows applies to the lattices only (allowed with --grains random: columns)");
  def.rows_horizontal = c.orientation == "rows";
  const RollingCase rc = c.rolling == "none" ? RollingCase::none
                         : c.rolling == "A"  ? RollingCase::A
                         : c.rolling == "B"  ? RollingCase::B
                                             : RollingCase::C;
  def.contact = apply_given_contact_flags(app, parsed, panel_contact(rc));
  if (run.snapshots.empty()) run.snapshots = panel_paper_snapshots(def.grains);
  if (run.until == 0.0) run.until = *std::max_element(run.snapshots.begin(), run.snapshots.end());
  char b[200];
  if (run.steps == 0) {
    for (double s : run.snapshots)
      if (s > run.until) {
        std::snprintf(b, sizeof b, "--snapshots: %g m is beyond --until %g m (allowed: <= --until)", s, run.until);
        return input_error(kProgram, b);
      }
    if (run.load_interval > run.until) {
      std::snprintf(b, sizeof b, "--load-interval: %g m is beyond --until %g m (allowed: <= --until)",
                    run.load_interval, run.until);
      return input_error(kProgram, b);
    }
  }
  resolve_contact_flags(config, def.contact);
  apply_quality_preset(app, flags, run, config);
  config.resolve("--until", run.until);
  config.resolve("--snapshots", run.snapshots);
  run.config_toml = config.effective();
  if (config.printing()) return {0, run.config_toml};
  run.out = flags.out.empty() ? "out/panel-" + c.grains + "-" + c.rolling : flags.out;
  run.pictures = !flags.no_pictures;
  run.restart = flags.restart;
  run.parameters = scene_parameters(c);
  return {};
}

ParseOutcome check_panel_setup(const PanelCommand& c, const Panel& panel) {
  if (c.run.steps == 0 && c.run.until >= panel.height) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "--until: %g m is beyond the panel's height %g m (allowed: < %g, the plates would meet)",
                  c.run.until, panel.height, panel.height);
    return input_error(kProgram, b);
  }
  if (const std::string problem = unwritable_folder(c.run.out, true); !problem.empty())
    return input_error(kProgram, "--out: " + problem);
  return {};
}

}  // namespace rolldem
