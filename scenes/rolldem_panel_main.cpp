// rolldem-panel: the panel in uniaxial compression (section 6.1 of the paper).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "contact_flags.h"
#include "panel.h"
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
  app.add_option("--dt", run.dt, "time step, s (default: from --dt-rule)")->check(finite_positive());
  app.add_option("--dt-rule", run.dt_rule,
                 "auto: --dt-safety x rolldem's estimate of the stable limit; paper: eq. 38")
      ->check(CLI::IsMember({"auto", "paper"}))->capture_default_str();
  app.add_option("--dt-safety", run.dt_safety, "fraction of the estimated limit used by --dt-rule auto")
      ->check(CLI::Range(1e-6, 1.0))->capture_default_str();
  app.add_option("--moment-dashpot", run.moment_dashpot,
                 "clamp: c_theta lowered to what the explicit scheme carries at dt (Table I's 0.4 is "
                 "~1000x critical); paper: keep it (it then saturates at its cap and chatters)")
      ->check(CLI::IsMember({"clamp", "paper"}))->capture_default_str();
  app.add_option("--until", run.until, "plate displacement to stop at, m (default: the last snapshot)")
      ->check(finite_positive());
  app.add_option("--steps", run.steps, "stop after exactly N steps (benchmarks)")->check(CLI::Range(1LL, 1LL << 50));
  app.add_option("--snapshots", run.snapshots, "displacements with a snapshot, m (default: the paper's)")
      ->check(finite_positive())->delimiter(',');
  app.add_option("--load-interval", run.load_interval, "displacement between rows of load.csv, m")
      ->check(finite_positive())->capture_default_str();
  int threads = 1;
  app.add_option("--threads", threads, "threads of the force pass (results identical for any count)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  std::string out;
  app.add_option("--out", out, "output folder (default: out/panel-<grains>-<rolling>)");
  bool no_pictures = false;
  app.add_flag("--no-pictures", no_pictures, "skip the PNG charts");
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
  if (run.snapshots.empty()) run.snapshots = panel_paper_snapshots(def.grains);
  if (run.until == 0.0) run.until = *std::max_element(run.snapshots.begin(), run.snapshots.end());
  for (double s : run.snapshots)
    if (s > run.until && run.steps == 0) {
      std::fprintf(stderr, "rolldem-panel: error: --snapshots: %g m is beyond --until %g m (allowed: <= --until)\n", s, run.until);
      return 2;
    }
  run.out = out.empty() ? "out/panel-" + grains + "-" + rolling : out;
  run.pictures = !no_pictures;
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
  sim.threads = threads;
  const SceneProbe probe{[&] { return def.rate * sim.time(); },
                         [&] { return panel_load(sim, panel); },
                         {}};
  std::fprintf(stderr, "rolldem-panel: %zu grains, %.1f x %.1f cm, %zu + %zu on the plates\n",
               sim.grains.size(), 100 * panel.width, 100 * panel.height, panel.top.size(),
               panel.bottom.size());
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
