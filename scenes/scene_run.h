// What every scene executable shares: choosing dt, the run loop with its checks, load rows,
// snapshots (CSV + VTK with nominal strains), config.toml, run.json, checkpoints and restarts,
// stopping on SIGINT/SIGTERM, and the pictures. Exit codes and guarantees: docs/reliability.md.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "simulation.h"

namespace rolldem {

// The default fraction of the estimated stable dt (--dt-safety).
inline constexpr double kDefaultDtSafety = 0.8;

// A --quality preset of a scene: the accuracy knobs it sets where their flags are not given.
// Each scene measures its own (docs/speed-accuracy.md): what is safe depends on the scene.
struct QualityPreset {
  const char* name;   // preview, standard or reference
  double dt_safety;   // fraction of the estimated stable dt, -
  double mass_scale;  // density scaling, -
  const char* what;   // what it is for, measured (for the help)
};

struct SceneRunOptions {
  double dt = 0.0;               // s; 0: from dt_rule
  std::string dt_rule = "auto";  // auto | paper
  double dt_safety = kDefaultDtSafety;  // fraction of the estimated limit used by `auto`
  // Density (mass) scaling, the usual quasi-static speed-up: every grain's m and I (and a
  // footing's I) times this, body-force accelerations divided by it so that the weights stay.
  // The stable dt grows as sqrt(mass_scale); inertia relative to the loading grows as it too
  // (the inertial number goes as rate sqrt(rho)), -.
  double mass_scale = 1.0;
  // Positions rounded to float32 after every step, as an engine storing them in float would
  // (the speed-accuracy study shows why rolldem keeps them in double).
  bool float32_positions = false;
  // clamp: lower c_theta to the largest value the explicit scheme carries at dt (an overdamped
  // moment dashpot relaxes within a step either way); paper: keep it, and let it chatter.
  std::string moment_dashpot = "clamp";
  Integrator integrator = Integrator::leapfrog;  // src/integrator.h
  double until = 0.0;            // loading displacement to stop at, m
  long long steps = 0;           // > 0: stop after exactly this many steps instead
  std::vector<double> snapshots; // displacements with a snapshot, m
  double load_interval = 5e-5;   // displacement between rows of load.csv, m
  std::filesystem::path out;     // output folder
  bool pictures = true;          // run tools/plot_scene.py at the end
  bool progress = true;          // on stderr when it is a terminal
  // The scene's own parameters: name and JSON value, for run.json; a restart must match them.
  std::vector<std::pair<std::string, std::string>> parameters;
  std::string config_toml;       // the effective configuration, written first as config.toml
  std::string plot_kind = "panel";
  // > 0: the run also stops as unstable when the energy ledger's balance has drifted by more
  // than this fraction of the work put in (explicit instability can create energy for a while
  // before the kinetic energy outgrows the input), -. 0: not checked.
  double balance_limit = 0.0;
  // Runs once dt is set and before loading starts (the reference state of the strains and
  // displacements is taken after it): e.g. settling under gravity. Returns an empty string, or
  // why the run cannot go on (exit code 3). Not run on a restart (the checkpoint holds the
  // state after it).
  std::function<std::string(Simulation&)> before_loading;
  // The scene's own values that shape the rest of the run and live outside the Simulation (the
  // slope's footing height at loading start, which before_loading sets): a checkpoint carries
  // them and a restart writes them back.
  std::vector<double*> scene_state;
  // A checkpoint (out/checkpoint.bin) is written at the end, when SIGINT or SIGTERM stops the
  // run, and every `checkpoint_every` of loading displacement (m), or of steps when
  // `checkpoint_in_steps`; 0: only the first two.
  double checkpoint_every = 0.0;
  bool checkpoint_in_steps = false;
  // Continue the run of this checkpoint instead of starting (empty: start). Everything that
  // shapes the results must be as it was (checked): the scene's parameters, dt and its rule,
  // load_interval and snapshots; until, steps, out, checkpoints and pictures may differ.
  std::filesystem::path restart;
};

// The file a run's checkpoints go to.
std::filesystem::path checkpoint_path(const std::filesystem::path& out);

// The scene supplies: how far it has loaded, and its load.
struct SceneProbe {
  std::function<double()> displacement;  // m
  std::function<double()> load;          // N, averaged over the load interval
  // More columns of load.csv, sampled at each row: name and value.
  std::vector<std::pair<std::string, std::function<double()>>> columns;
};

struct SceneRunResult {
  // 0 ok, 2 bad input (a checkpoint refused, no dt), 3 unstable, 4 an output write failed,
  // 128 + the signal's number when SIGINT or SIGTERM stopped it (checkpoint written).
  int exit_code = 0;
  std::string message;
  double dt = 0.0;
  long long steps = 0;           // the step count reached
  long long steps_run = 0;       // of them, run by this call (a restart continues the count)
  double wall_seconds = 0.0;     // of this call
  double peak_load = 0.0, peak_displacement = 0.0;
};

// Runs `sim` (built, dt unset) under `options`, writing into options.out.
SceneRunResult run_scene(Simulation& sim, const SceneProbe& probe, const SceneRunOptions& options,
                         const std::string& scene_name);

}  // namespace rolldem
