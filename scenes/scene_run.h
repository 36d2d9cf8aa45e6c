// What every scene executable shares: choosing dt, the run loop with its checks, load rows,
// snapshots (CSV + VTK with nominal strains), config.toml, run.json and the pictures.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "simulation.h"

namespace rolldem {

struct SceneRunOptions {
  double dt = 0.0;               // s; 0: from dt_rule
  std::string dt_rule = "auto";  // auto | paper
  double dt_safety = 0.8;        // fraction of the estimated limit used by `auto`
  // clamp: lower c_theta to the largest value the explicit scheme carries at dt (an overdamped
  // moment dashpot relaxes within a step either way); paper: keep it, and let it chatter.
  std::string moment_dashpot = "clamp";
  double until = 0.0;            // loading displacement to stop at, m
  long long steps = 0;           // > 0: stop after exactly this many steps instead
  std::vector<double> snapshots; // displacements with a snapshot, m
  double load_interval = 5e-5;   // displacement between rows of load.csv, m
  std::filesystem::path out;     // output folder
  bool pictures = true;          // run tools/plot_scene.py at the end
  bool progress = true;          // on stderr when it is a terminal
  std::string parameters_json;   // the scene's own parameters, a JSON object, for run.json
  std::string config_toml;       // the effective configuration, written first as config.toml
  std::string plot_kind = "panel";
  // > 0: the run also stops as unstable when the energy ledger's balance has drifted by more
  // than this fraction of the work put in (explicit instability can create energy for a while
  // before the kinetic energy outgrows the input), -. 0: not checked.
  double balance_limit = 0.0;
  // Runs once dt is set and before loading starts (the reference state of the strains and
  // displacements is taken after it): e.g. settling under gravity. Returns an empty string, or
  // why the run cannot go on (exit code 3).
  std::function<std::string(Simulation&)> before_loading;
};

// The scene supplies: how far it has loaded, and its load.
struct SceneProbe {
  std::function<double()> displacement;  // m
  std::function<double()> load;          // N, averaged over the load interval
  // More columns of load.csv, sampled at each row: name and value.
  std::vector<std::pair<std::string, std::function<double()>>> columns;
};

struct SceneRunResult {
  int exit_code = 0;            // 0 ok, 3 unstable, 4 output failed
  std::string message;
  double dt = 0.0;
  long long steps = 0;
  double wall_seconds = 0.0;
  double peak_load = 0.0, peak_displacement = 0.0;
};

// Runs `sim` (built, dt unset) under `options`, writing into options.out.
SceneRunResult run_scene(Simulation& sim, const SceneProbe& probe, const SceneRunOptions& options,
                         const std::string& scene_name);

}  // namespace rolldem
