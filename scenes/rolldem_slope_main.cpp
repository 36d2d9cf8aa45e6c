// rolldem-slope: the slope loaded by a rotating rigid footing (section 6.2 of the paper).
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "config_file.h"
#include "contact_flags.h"
#include "quality_presets.h"
#include "scene_flags.h"
#include "scene_run.h"
#include "settle.h"
#include "slope.h"

using namespace rolldem;

int main(int argc, char** argv) {
  CLI::App app{"rolldem-slope: a granular slope loaded by a rigid footing on its crest, free to "
               "turn about its point A (Li, Chu & Feng 2005, section 6.2). SI units.",
               "rolldem-slope"};
  std::string mode_name = "landslide";
  app.add_option("--mode", mode_name,
                 "landslide (Table II, gravity, 0.69 m/s), avalanche (no dashpots, body force "
                 "ramped at 226.4 m/s^3 to 10 m/s^2) or cracking (Table III, b 60.5 H 35.5 L 30 "
                 "a 20 cm, 6.9 m/s)")
      ->check(CLI::IsMember({"landslide", "avalanche", "cracking"}))->capture_default_str();
  // Parsed into a scratch definition; only the flags given replace the mode's defaults.
  SlopeDef given;
  app.add_option("--b", given.b, "horizontal run of the slope face, m")->check(finite_positive());
  app.add_option("--H", given.H, "height of the slope, m")->check(finite_positive());
  app.add_option("--L", given.L, "crest width behind the face, m")->check(finite_positive());
  app.add_option("--a", given.a, "footing width, m (<= L)")->check(finite_positive());
  app.add_option("--rate", given.rate, "downward speed of the footing's point A, m/s")->check(finite_positive());
  app.add_option("--body-force", given.body_force, "body-force acceleration, downwards, m/s^2")
      ->check(finite_non_negative());
  app.add_option("--body-force-ramp", given.body_force_ramp,
                 "growth rate of the body force from the start of loading, m/s^3 (0: constant)")
      ->check(finite_non_negative());
  app.add_option("--footing-inertia", given.footing_inertia,
                 "moment of inertia of the footing about A, kg m^2 (default: a bar of the mass of "
                 "the grain row under it)")->check(finite_positive());
  ContactParams parsed;
  add_contact_flags(app, parsed);
  SettleOptions settling;
  app.add_option("--settle-ratio", settling.kinetic_ratio,
                 "settled when the kinetic energy falls below this fraction of its peak, - (0: no "
                 "settling; only under a constant body force)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  app.add_option("--settle-damping", settling.damping_rate,
                 "background damping rate while settling, 1/s (default 0.05/dt)")->check(finite_positive());
  SceneRunOptions run;
  SceneRunFlags flags;
  add_scene_run_flags(app, run, flags, "the footing's point A", "out/slope-<mode>",
                      slope_quality_presets());
  ConfigFile config(app);
  if (const int code = parse_or_exit_code(app, argc, argv); code >= 0) return code;

  const SlopeMode mode = mode_name == "avalanche" ? SlopeMode::avalanche
                         : mode_name == "cracking" ? SlopeMode::cracking
                                                   : SlopeMode::landslide;
  SlopeDef def = slope_paper_def(mode);
  for (auto [flag, field] : {std::pair{"--b", &SlopeDef::b}, {"--H", &SlopeDef::H},
                             {"--L", &SlopeDef::L}, {"--a", &SlopeDef::a},
                             {"--rate", &SlopeDef::rate}, {"--body-force", &SlopeDef::body_force},
                             {"--body-force-ramp", &SlopeDef::body_force_ramp},
                             {"--footing-inertia", &SlopeDef::footing_inertia}}) {
    if (app.count(flag) > 0) def.*field = given.*field;
    if (def.*field > 0.0) config.resolve(flag, def.*field);  // 0: derived when the slope is built
  }
  def.contact = apply_given_contact_flags(app, parsed, def.contact);
  auto refuse = [](const char* line) {
    std::fprintf(stderr, "rolldem-slope: error: %s\n", line);
    return 2;
  };
  if (def.a > def.L) return refuse("--a: the footing is wider than the crest (allowed: a <= L)");
  if (def.H < 4.0 * def.r || def.b + def.L < 8.0 * def.r)
    return refuse("--H, --b, --L: the slope holds too few grains (allowed: H >= 2 cm, b + L >= 4 cm)");
  if (const int code = finish_scene_run_flags(app, run, flags, slope_paper_snapshots(mode),
                                              "out/slope-" + mode_name);
      code >= 0)
    return code;
  resolve_contact_flags(config, def.contact);
  apply_quality_preset(app, flags, run, config);
  config.resolve("--until", run.until);
  config.resolve("--snapshots", run.snapshots);
  if (const int code = config.print_exit_code(); code >= 0) return code;
  run.config_toml = config.effective();
  run.plot_kind = "slope";
  // At the chosen dt the balance stays within 10% of the work put in over the paper's runs and
  // within 46% over the 200,000 steps of a tenth of the rate (docs/results-slope.md); 4% beyond
  // the stability limit it is off by more than all of it.
  run.balance_limit = 1.0;

  Simulation sim(flags.skin_length(def.r, 0.1));
  Slope slope = build_slope(sim, def);
  sim.threads = flags.thread_count();
  const bool settles = settling.kinetic_ratio > 0.0 && def.body_force > 0.0 && def.body_force_ramp == 0.0;
  SettleResult settled;
  double footing_dt_limit = 0.0;
  run.before_loading = [&](Simulation& s) -> std::string {
    s.plates.rolling.c = s.grain_contact.c_theta;  // as run_scene may have clamped it
    if (settles) {
      settled = settle(s, settling);
      if (!settled.settled) return settled.message;
    }
    const std::vector<double> levers = place_footing(s, slope, def);
    footing_dt_limit = footing_rotation_dt_limit(s.footings.front(), def.contact.k_n, levers);
    if (s.dt >= footing_dt_limit) {
      char b[200];
      std::snprintf(b, sizeof b, "dt %.4g s is beyond the footing's rotation limit %.4g s (raise --footing-inertia)",
                    s.dt, footing_dt_limit);
      return b;
    }
    return {};
  };
  run.scene_state = {&slope.footing_y0};  // set by place_footing, read by footing_displacement
  const Footing& footing = sim.footings.front();
  const SceneProbe probe{
      [&] { return footing_displacement(sim, slope); },
      [&] { return footing_reaction(sim, slope); },
      {{"footing_rotation", [&] { return sim.walls[slope.footing_wall].theta; }},
       {"footing_moment", [&] { return sim.walls[slope.footing_wall].moment; }},
       {"footing_kinetic", [&] { return footing_kinetic_energy(footing, sim.walls[slope.footing_wall]); }},
       {"external_work", [&] { return sim.energy().external_work; }},
       {"body_force", [&] { return sim.body_force.at(sim.time()).y; }}}};

  const ContactParams& p = def.contact;
  run.parameters = {{"mode", "\"" + mode_name + "\""},
                    {"rolling_force", p.rolling_force == RollingForceMode::paper ? "\"paper\"" : "\"torque\""}};
  for (const auto& [name, value] :
       {std::pair{"b", def.b}, {"H", def.H}, {"L", def.L}, {"a", def.a}, {"r", def.r},
        {"rho", def.rho}, {"k_n", p.k_n}, {"c_n", p.c_n}, {"k_s", p.k_s}, {"c_s", p.c_s},
        {"mu_s", p.mu_s}, {"k_r", p.k_r}, {"c_r", p.c_r}, {"mu_r", p.mu_r},
        {"k_theta", p.k_theta}, {"c_theta", p.c_theta},
        {"rolling_eccentricity", p.rolling_eccentricity}, {"rate", def.rate},
        {"body_force", def.body_force}, {"body_force_ramp", def.body_force_ramp},
        {"footing_inertia", footing.inertia}})
    run.parameters.emplace_back(name, exact_number(value));
  run.parameters.emplace_back("grains", std::to_string(sim.grains.size()));
  run.parameters.emplace_back("bottom_grains", std::to_string(slope.bottom.size()));
  run.parameters.emplace_back("right_grains", std::to_string(slope.right.size()));
  std::fprintf(stderr, "rolldem-slope: %s, %zu grains (the paper: 3710), %zu on the bottom, %zu on the right; footing I_A %.3g kg m^2\n",
               mode_name.c_str(), sim.grains.size(), slope.bottom.size(), slope.right.size(), footing.inertia);
  const SceneRunResult r = run_scene(sim, probe, run, "rolldem-slope");
  if (settles && settled.steps > 0)
    std::fprintf(stderr, "rolldem-slope: settled in %lld steps (%.4g s), kinetic energy %.3g of its peak\n",
                 settled.steps, settled.seconds,
                 settled.peak_kinetic > 0 ? settled.final_kinetic / settled.peak_kinetic : 0.0);
  if (r.exit_code != 0) {
    std::fprintf(stderr, "rolldem-slope: %s: %s\n", r.exit_code == 3 ? "unstable" : "error", r.message.c_str());
    return r.exit_code;
  }
  // A restart skips before_loading, where the footing's limit is found.
  char limit[80] = "";
  if (footing_dt_limit > 0.0) std::snprintf(limit, sizeof limit, " (footing rotation limit %.3g s)", footing_dt_limit);
  std::fprintf(stderr, "rolldem-slope: %lld steps of %.4g s in %.1f s%s; peak reaction %.4g N at %.3g mm; wrote %s\n",
               r.steps, r.dt, r.wall_seconds, limit, r.peak_load, 1e3 * r.peak_displacement,
               run.out.c_str());
  return 0;
}
