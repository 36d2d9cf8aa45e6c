// rolldem-study scenes: the knobs of issue 4 as real runs of the panel and the slope, each
// compared with a converged reference (tools/study/scene_study.h), into OUT/scenes.csv and the
// charts of tools/plot_study_scenes.py. Runs are separate processes (the sweep's runner), one at
// a time by default so that their wall times compare; a rerun skips the finished ones.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "atomic_file.h"
#include "contact_flags.h"
#include "plot_script.h"
#include "scene_study.h"
#include "study_registry.h"
#include "sweep_runner.h"

namespace rolldem {

namespace {

constexpr const char* kProgram = "rolldem-study scenes";

int scenes_study(int argc, char** argv) {
  CLI::App app{"rolldem-study scenes: speed against accuracy on the S.G. panel (case C, the "
               "default scene) and the landslide slope. Each knob's runs are compared with a "
               "reference run (a third of the rate, half the dt): relative L2 error of the load "
               "curve, error of the peak load and of its displacement, relative L2 error of the "
               "effective-strain field at the last common snapshot; wall time and speed-up over "
               "the default run. Writes OUT/scenes.csv and OUT/*.png.",
               kProgram};
  bool quick = false, no_pictures = false;
  std::string scene = "all";
  std::string out = "out/study";
  int jobs = 1;
  std::vector<std::string> only;
  app.add_flag("--quick", quick, "the panel to 6 mm instead of 3.6 cm, fewer points (about 8 minutes)");
  app.add_option("--scene", scene, "which scenes")->check(CLI::IsMember({"panel", "slope", "all"}))->capture_default_str();
  app.add_option("--out", out, "output folder (runs in OUT/SCENE/KNOB=VALUE)")->capture_default_str();
  app.add_option("--jobs", jobs,
                 "runs at once (1 keeps the wall times comparable: every run is on one thread "
                 "but the threads knob's)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--only", only,
                 "run just these knobs (comma-separated, e.g. quality,rate) besides the reference "
                 "and default runs every comparison needs")
      ->delimiter(',');
  app.add_flag("--no-pictures", no_pictures, "skip the charts");
  if (const int code = parse_or_exit_code(app, argc, argv); code >= 0) return code;

  const std::filesystem::path bin = std::filesystem::canonical("/proc/self/exe").parent_path();
  std::vector<StudyMatrix> matrices;
  if (scene != "slope") matrices.push_back(panel_study_matrix(quick));
  if (scene != "panel") matrices.push_back(slope_study_matrix(quick));
  for (const std::string& knob : only) {
    bool known = false;
    for (const StudyMatrix& m : matrices)
      for (const StudyRun& r : m.runs) known = known || r.knob == knob;
    if (!known) {
      std::fprintf(stderr, "%s: error: --only: no knob '%s' in the matrix (allowed: the knob column of scenes.csv)\n",
                   kProgram, knob.c_str());
      return 2;
    }
  }
  if (!only.empty())
    for (StudyMatrix& m : matrices) m = restricted_to(m, only);

  std::string csv = std::string(kStudyCsvHeader) + "\n";
  for (const StudyMatrix& m : matrices) {
    const std::filesystem::path exe = bin / ("rolldem-" + m.scene);
    std::vector<SweepRun> runs;
    std::vector<std::string> configs;
    try {
      for (const StudyRun& r : m.runs) {
        const std::filesystem::path folder = std::filesystem::path(out) / m.scene / r.label();
        SweepRun run{{{"knob", r.knob}, {"value", r.value}}, folder, {exe.string(), "--out", folder.string()}};
        for (const std::string& f : study_run_flags(m, r)) run.command.push_back(f);
        configs.push_back(planned_config(run));
        runs.push_back(std::move(run));
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: error: %s\n", kProgram, e.what());
      return 2;
    }
    std::fprintf(stderr, "%s: %s, %zu runs\n", kProgram, m.scene.c_str(), runs.size());
    const SweepOutcome outcome = run_sweep(runs, configs, jobs, stderr);
    if (outcome.interrupted) return 130;
    for (const StudyRow& row : evaluate_study(m, out)) csv += study_csv_line(row) + "\n";
  }
  const std::filesystem::path table = std::filesystem::path(out) / "scenes.csv";
  try {
    write_file_atomically(table, csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kProgram, e.what());
    return 4;
  }
  std::fprintf(stderr, "%s: wrote %s\n", kProgram, table.c_str());
  if (!no_pictures) run_plot_script("plot_study_scenes.py", {table.string()}, kProgram);
  return 0;
}

const StudyCommandRegistration registration{
    {"scenes", "the knobs on the panel and the slope against a converged reference", scenes_study}};

}  // namespace

}  // namespace rolldem
