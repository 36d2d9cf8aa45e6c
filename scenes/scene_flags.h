// The command-line flags every scene executable shares: the time step, when to stop, the
// snapshots and the outputs (SceneRunOptions), with the same names in the panel and the slope.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "config_file.h"
#include "scene_run.h"

namespace rolldem {

struct SceneRunFlags {
  int threads = 0;           // threads of the step's loops, 0: one per idle core
  double skin = 0.0;         // broad-phase skin as a fraction of the smallest radius, -; 0: the scene's
  double skin_length(double r_min, double scene_default) const;  // m
  std::string quality;       // --quality preset ("" = none given)
  const std::vector<QualityPreset>* presets = nullptr;  // the scene's, set by add_scene_run_flags
  int thread_count() const;  // threads, or idle_core_threads() for 0
  std::string out;           // output folder ("" = the scene's default)
  bool no_pictures = false;
  std::string checkpoint_every;  // as given (parsed into SceneRunOptions::checkpoint_every)
  std::string restart;       // checkpoint to continue ("" = start)
};

// --integrator leapfrog|velocity-verlet|euler (src/integrator.h), for the scenes and rolldem-pair.
void add_integrator_flag(CLI::App& app, Integrator& method);

// Adds --quality --dt --dt-rule --dt-safety --mass-scale --float32-positions --moment-dashpot
// --integrator --until --steps --snapshots --load-interval --threads --skin --out --no-pictures
// --checkpoint-every --restart (rolldem-panel's parse layer and rolldem-slope both use them). `loaded`: what the loading displacement is of, for the help
// ("the top plate", "the footing's point A"); `default_out`: the output folder's default, for
// the help; `presets`: the scene's --quality presets (kept by reference).
void add_scene_run_flags(CLI::App& app, SceneRunOptions& run, SceneRunFlags& flags,
                         const std::string& loaded, const std::string& default_out,
                         const std::vector<QualityPreset>& presets);

// Applies flags.quality (if any) to the options whose flags were not given, and records the
// values in `config` so that config.toml repeats the run.
void apply_quality_preset(const CLI::App& app, const SceneRunFlags& flags, SceneRunOptions& run,
                          ConfigFile& config);

// After parsing: the paper's snapshots unless --snapshots, --until the last snapshot unless
// given, the output folder and pictures. Returns 2 after a one-line error "PROGRAM: error: ..."
// when a snapshot lies beyond --until, else -1.
int finish_scene_run_flags(const CLI::App& app, SceneRunOptions& run, const SceneRunFlags& flags,
                           const std::vector<double>& paper_snapshots, const std::string& default_out);

}  // namespace rolldem
