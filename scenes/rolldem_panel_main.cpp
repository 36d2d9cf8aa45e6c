// rolldem-panel: the panel in uniaxial compression (section 6.1 of the paper).
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "contact_flags.h"
#include "panel.h"
#include "scene_flags.h"
#include "scene_run.h"

using namespace rolldem;

int main(int argc, char** argv) {
  CLI::App app{"rolldem-panel: uniaxial compression of a granular panel between rigid plates "
               "(Li, Chu & Feng 2005, section 6.1). SI units.",
               "rolldem-panel"};
  PanelDef def;
  std::string grains = "small", orientation = "columns", rolling = "C";
  app.add_option("--grains", grains,
                 "small (S.G., 4950 grains r = 5 mm), large (L.G., 1225 grains r = 10 mm) or random "
                 "(R.G., 3679 grains r = 4.35/5.8/7.25 mm, 80 x 60 cm, packed from --seed)")
      ->check(CLI::IsMember({"small", "large", "random"}))->capture_default_str();
  app.add_option("--seed", def.seed, "seed of the R.G. packing")->capture_default_str();
  app.add_option("--orientation", orientation,
                 "close-packed lines vertical (columns, 86.7 cm wide x 50 cm tall) or horizontal (rows)")
      ->check(CLI::IsMember({"columns", "rows"}))->capture_default_str();
  app.add_option("--rolling", rolling, "the paper's rolling case: none, A, B or C")
      ->check(CLI::IsMember({"none", "A", "B", "C"}))->capture_default_str();
  ContactParams parsed = def.contact;
  add_contact_flags(app, parsed);
  app.add_option("--plate-mu", def.plate_mu, "sliding coefficient of the boundary grains on the plates, -")
      ->check(finite_non_negative())->capture_default_str();
  app.add_option("--rate", def.rate, "speed of the top plate, m/s")->check(finite_positive())->capture_default_str();
  SceneRunOptions run;
  SceneRunFlags flags;
  add_scene_run_flags(app, run, flags, "the top plate", "out/panel-<grains>-<rolling>");
  ConfigFile config(app);
  if (const int code = parse_or_exit_code(app, argc, argv); code >= 0) return code;

  def.grains = grains == "large"    ? PanelGrains::large
               : grains == "random" ? PanelGrains::random
                                    : PanelGrains::small;
  if (def.grains == PanelGrains::random && orientation == "rows") {
    std::fprintf(stderr, "rolldem-panel: error: --orientation: rows applies to the lattices only (allowed with --grains random: columns)\n");
    return 2;
  }
  def.rows_horizontal = orientation == "rows";
  const RollingCase rc = rolling == "none" ? RollingCase::none
                         : rolling == "A"  ? RollingCase::A
                         : rolling == "B"  ? RollingCase::B
                                           : RollingCase::C;
  def.contact = apply_given_contact_flags(app, parsed, panel_contact(rc));
  if (const int code = finish_scene_run_flags(app, run, flags, panel_paper_snapshots(def.grains),
                                              "out/panel-" + grains + "-" + rolling);
      code >= 0)
    return code;
  resolve_contact_flags(config, def.contact);
  config.resolve("--until", run.until);
  config.resolve("--snapshots", run.snapshots);
  if (const int code = config.print_exit_code(); code >= 0) return code;
  run.config_toml = config.effective();
  const ContactParams& p = def.contact;
  std::ostringstream json;
  json << "{\"grains\": \"" << grains << "\", \"orientation\": \"" << orientation
       << "\", \"rolling\": \"" << rolling << "\", \"normal_law\": \""
       << (p.normal_law == NormalLaw::linear ? "linear" : "exp") << "\", \"k_n\": " << p.k_n
       << ", \"c_n\": " << p.c_n << ", \"k_s\": " << p.k_s << ", \"c_s\": " << p.c_s
       << ", \"mu_s\": " << p.mu_s << ", \"k_r\": " << p.k_r << ", \"c_r\": " << p.c_r
       << ", \"mu_r\": " << p.mu_r << ", \"k_theta\": " << p.k_theta << ", \"c_theta\": " << p.c_theta
       << ", \"rolling_eccentricity\": " << p.rolling_eccentricity << ", \"rolling_force\": \""
       << (p.rolling_force == RollingForceMode::paper ? "paper" : "torque") << "\", \"plate_mu\": "
       << def.plate_mu << ", \"rate\": " << def.rate << ", \"until\": " << run.until << "}";
  run.parameters_json = json.str();

  Simulation sim(0.1 * (def.grains == PanelGrains::large ? 0.010 : 0.00435));
  const Panel panel = build_panel(sim, def);
  sim.threads = flags.thread_count();
  const SceneProbe probe{[&] { return def.rate * sim.time(); },
                         [&] { return panel_load(sim, panel); },
                         {}};
  std::fprintf(stderr, "rolldem-panel: %zu grains, %.1f x %.1f cm, %zu + %zu on the plates, %d thread%s\n",
               sim.grains.size(), 100 * panel.width, 100 * panel.height, panel.top.size(),
               panel.bottom.size(), sim.threads, sim.threads == 1 ? "" : "s");
  const SceneRunResult r = run_scene(sim, probe, run, "rolldem-panel");
  if (r.exit_code != 0) {
    std::fprintf(stderr, "rolldem-panel: %s: %s\n", r.exit_code == 3 ? "unstable" : "error", r.message.c_str());
    return r.exit_code;
  }
  std::fprintf(stderr, "rolldem-panel: %lld steps of %.4g s in %.1f s (%.3g particle-steps/s); peak load %.4g N at %.3g mm; wrote %s\n",
               r.steps, r.dt, r.wall_seconds, double(r.steps) * sim.grains.size() / r.wall_seconds,
               r.peak_load, 1e3 * r.peak_displacement, run.out.c_str());
  return 0;
}
