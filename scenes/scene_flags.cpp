#include "scene_flags.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "config_file.h"
#include "contact_flags.h"
#include "thread_count.h"

namespace rolldem {

namespace {

// "0.003m" (loading displacement) or "20000steps".
std::string parse_checkpoint_interval(const std::string& text, SceneRunOptions& run) {
  const std::string allowed =
      "a number > 0 followed by m (displacement) or steps, e.g. 0.003m or 20000steps";
  const bool steps = text.ends_with("steps");
  const std::size_t digits = text.size() - (steps ? 5 : text.ends_with("m") ? 1 : text.size());
  const std::string number = text.substr(0, digits);
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (number.empty() || used != number.size() || !std::isfinite(value) || !(value > 0.0) ||
      (steps && value != std::floor(value)))
    return "'" + text + "' is not an interval (allowed: " + allowed + ")";
  run.checkpoint_every = value;
  run.checkpoint_in_steps = steps;
  return {};
}

}  // namespace

void apply_quality_preset(const CLI::App& app, const SceneRunFlags& flags, SceneRunOptions& run,
                          ConfigFile& config) {
  for (const QualityPreset& q : *flags.presets) {
    if (flags.quality != q.name) continue;
    if (app.count("--dt-safety") == 0) run.dt_safety = q.dt_safety;
    if (app.count("--mass-scale") == 0) run.mass_scale = q.mass_scale;
  }
  config.resolve("--dt-safety", run.dt_safety);
  config.resolve("--mass-scale", run.mass_scale);
}

double SceneRunFlags::skin_length(double r_min, double scene_default) const {
  return (skin > 0.0 ? skin : scene_default) * r_min;
}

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
                         const std::string& loaded, const std::string& default_out,
                         const std::vector<QualityPreset>& scene_presets) {
  flags.presets = &scene_presets;
  std::string presets;
  std::vector<std::string> names;
  for (const QualityPreset& q : scene_presets) {
    presets += std::string(presets.empty() ? "" : "; ") + q.name + ": --dt-safety " +
               exact_number(q.dt_safety) + " --mass-scale " + exact_number(q.mass_scale) + " (" + q.what + ")";
    names.push_back(q.name);
  }
  app.add_option("--quality", flags.quality,
                 "accuracy preset, for the flags not given (docs/speed-accuracy.md): " + presets)
      ->check(CLI::IsMember(names));
  app.add_option("--dt", run.dt, "time step, s (default: from --dt-rule)")->check(finite_positive());
  app.add_option("--dt-rule", run.dt_rule,
                 "auto: --dt-safety x rolldem's estimate of the stable limit; paper: eq. 38")
      ->check(CLI::IsMember({"auto", "paper"}))->capture_default_str();
  app.add_option("--dt-safety", run.dt_safety, "fraction of the estimated limit used by --dt-rule auto")
      ->check(finite_in_range(1e-6, 1.0))->capture_default_str();
  app.add_option("--mass-scale", run.mass_scale,
                 "density scaling: grain masses and inertias times this, body forces kept; dt "
                 "grows as its square root, and so does the inertia relative to the loading, -")
      ->check(finite_in_range(1e-4, 1e4))->capture_default_str();
  app.add_flag("--float32-positions", run.float32_positions,
               "round positions to float32 after every step, as a float engine stores them (to "
               "show why rolldem keeps double)");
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
                 "threads, 0 = one per idle core (cores less the threads running elsewhere); "
                 "results are identical bit for bit for any count")
      ->check(CLI::Range(0, 64))->capture_default_str();
  app.add_option("--skin", flags.skin,
                 "broad-phase skin, as a fraction of the smallest radius (default: the scene's); "
                 "speed only, results are identical for any skin, -")
      ->check(finite_in_range(0.01, 10.0));
  app.add_option("--out", flags.out, "output folder (default: " + default_out + ")");
  app.add_flag("--no-pictures", flags.no_pictures, "skip the PNG charts");
  app.add_option("--checkpoint-every", flags.checkpoint_every,
                 "also write OUT/checkpoint.bin every so much loading displacement (0.003m) or so "
                 "many steps (20000steps); it is always written at the end and on SIGINT/SIGTERM")
      ->check(CLI::Validator(
          [&run](std::string& text) { return parse_checkpoint_interval(text, run); }, "INTERVAL",
          "INTERVAL"));
  app.add_option("--restart", flags.restart,
                 "continue the run of this checkpoint, bit for bit; give the flags it was started "
                 "with (--until, --steps, --out, --threads, --checkpoint-every may change)")
      ->check(CLI::ExistingFile);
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
  run.restart = flags.restart;
  return -1;
}

}  // namespace rolldem
