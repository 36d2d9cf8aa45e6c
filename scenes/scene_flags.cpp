#include "scene_flags.h"

#include <algorithm>
#include <cstdio>

#include "contact_flags.h"
#include "thread_count.h"

namespace rolldem {

void add_integrator_flag(CLI::App& app, Integrator& method) {
  add_choice_option(app, "--integrator", method,
                    {{"leapfrog", Integrator::leapfrog},
                     {"velocity-verlet", Integrator::velocity_verlet},
                     {"euler", Integrator::euler}},
                    "time integration: leapfrog (central difference); velocity-verlet (the same "
                    "positions, whole-step velocities in the energy ledger); euler (forward Euler, "
                    "unstable at any dt: for the speed-accuracy study)");
}

void add_scene_run_flags(CLI::App& app, SceneRunOptions& run, SceneRunFlags& flags,
                         const std::string& loaded, const std::string& default_out) {
  app.add_option("--dt", run.dt, "time step, s (default: from --dt-rule)")->check(finite_positive());
  app.add_option("--dt-rule", run.dt_rule,
                 "auto: --dt-safety x rolldem's estimate of the stable limit; paper: eq. 38")
      ->check(CLI::IsMember({"auto", "paper"}))->capture_default_str();
  app.add_option("--dt-safety", run.dt_safety, "fraction of the estimated limit used by --dt-rule auto")
      ->check(finite_in_range(1e-6, 1.0))->capture_default_str();
  app.add_option("--moment-dashpot", run.moment_dashpot,
                 "clamp: c_theta lowered to what the explicit scheme carries at dt (the tables' 0.4 "
                 "is ~1000x critical); paper: keep it (it then saturates at its cap and chatters)")
      ->check(CLI::IsMember({"clamp", "paper"}))->capture_default_str();
  add_integrator_flag(app, run.integrator);
  app.add_option("--until", run.until,
                 "displacement of " + loaded + " to stop at, m (default: the last snapshot)")
      ->check(finite_positive());
  app.add_option("--steps", run.steps, "stop after exactly N loading steps (benchmarks)")
      ->check(CLI::Range(1LL, 1LL << 50));
  app.add_option("--snapshots", run.snapshots,
                 "displacements of " + loaded + " with a snapshot, m (default: the paper's)")
      ->check(finite_positive())->delimiter(',');
  app.add_option("--load-interval", run.load_interval,
                 "displacement of " + loaded + " between rows of load.csv, m")
      ->check(finite_positive())->capture_default_str();
  app.add_option("--threads", flags.threads,
                 "OpenMP threads, 0 = one per idle core (cores less the threads running elsewhere); "
                 "results are identical bit for bit for any count")
      ->check(CLI::Range(0, 64))->capture_default_str();
  app.add_option("--out", flags.out, "output folder (default: " + default_out + ")");
  app.add_flag("--no-pictures", flags.no_pictures, "skip the PNG charts");
}

int SceneRunFlags::thread_count() const { return threads > 0 ? threads : idle_core_threads(); }

int finish_scene_run_flags(const CLI::App& app, SceneRunOptions& run, const SceneRunFlags& flags,
                           const std::vector<double>& paper_snapshots, const std::string& default_out) {
  if (run.snapshots.empty()) run.snapshots = paper_snapshots;
  if (run.until == 0.0) run.until = *std::max_element(run.snapshots.begin(), run.snapshots.end());
  for (double s : run.snapshots)
    if (s > run.until && run.steps == 0) {
      std::fprintf(stderr, "%s: error: --snapshots: %g m is beyond --until %g m (allowed: <= --until)\n",
                   app.get_name().c_str(), s, run.until);
      return 2;
    }
  run.out = flags.out.empty() ? default_out : flags.out;
  run.pictures = !flags.no_pictures;
  return -1;
}

}  // namespace rolldem
