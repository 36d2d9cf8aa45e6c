// rolldem-sweep: a scene run over the cartesian product of parameter values, as separate
// processes in parallel, resumable, with a summary and comparison charts (README, "Sweeps").
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "contact_flags.h"
#include "plot_script.h"
#include "run_folder.h"
#include "shell_quote.h"
#include "sweep_runner.h"
#include "sweep_summary.h"

using namespace rolldem;

namespace {

constexpr const char* kProgram = "rolldem-sweep";

int fail(const std::string& message) {
  std::fprintf(stderr, "%s: error: %s\n", kProgram, message.c_str());
  return 2;
}

struct SummaryOptions {
  double band_strain = 0.05;  // effective strain above which a grain counts as in a band, -
  double maps_at = 0.0;       // m; 0: each run's last snapshot
  bool no_pictures = false;
};

void add_summary_flags(CLI::App& app, SummaryOptions& o) {
  app.add_option("--band-strain", o.band_strain,
                 "effective strain above which a grain counts as in a shear band (band_fraction in summary.csv), -")
      ->check(finite_positive())->capture_default_str();
  app.add_option("--maps-at", o.maps_at,
                 "displacement of the effective-strain maps, m: each run's snapshot nearest to it "
                 "(default: each run's last snapshot)")
      ->check(finite_positive());
  app.add_flag("--no-pictures", o.no_pictures,
               "skip the comparison charts (sweep-loads.png, sweep-effective-strain.png)");
}

int summarize(const std::filesystem::path& dir, const SummaryOptions& o) {
  try {
    const std::vector<RunSummary> rows = write_summary(dir, o.band_strain);
    std::fprintf(stderr, "%s: %zu runs in %s\n", kProgram, rows.size(), (dir / "summary.csv").c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kProgram, e.what());
    return 4;
  }
  if (!o.no_pictures) {
    std::vector<std::string> args{dir.string()};
    if (o.maps_at > 0.0) args.insert(args.end(), {"--maps-at", exact_number(o.maps_at)});
    run_plot_script("plot_sweep.py", args, kProgram);
  }
  return 0;
}

int collect_main(int argc, char** argv) {
  CLI::App app{"rolldem-sweep collect: summary.csv and the comparison charts of every run folder below "
               "DIR (made by rolldem-sweep here, or by --emit-jobs lines anywhere and copied in)",
               "rolldem-sweep collect"};
  std::string dir;
  app.add_option("DIR", dir, "folder holding the run folders")->required()->check(CLI::ExistingDirectory);
  SummaryOptions summary;
  add_summary_flags(app, summary);
  if (const int code = parse_or_exit_code(app, argc, argv); code >= 0) return code;
  return summarize(dir, summary);
}

// The emitted job of one run: this program sweeping that run's point alone (so it is resumable
// and writes the same folder and status.json), without a summary.
std::string job_line(const std::filesystem::path& self, const std::string& scene, const SweepRun& run,
                     const std::filesystem::path& out, const std::string& executable, bool run_pictures,
                     const std::vector<std::string>& extra) {
  std::string line = shell_quoted(self.string()) + " " + scene;
  for (const auto& [key, value] : run.point) line += " --set " + shell_quoted(key + "=" + value);
  line += " --out " + shell_quoted(out.string()) + " --jobs 1 --no-summary";
  if (!executable.empty()) line += " --executable " + shell_quoted(executable);
  if (run_pictures) line += " --run-pictures";
  if (!extra.empty()) line += " --";
  for (const std::string& a : extra) line += " " + shell_quoted(a);
  return line + "\n";
}

int sweep_main(int argc, char** argv) {
  // Everything after "--" goes to every run.
  int own = argc;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--") {
      own = i;
      break;
    }
  const std::vector<std::string> extra(argv + std::min(own + 1, argc), argv + argc);

  CLI::App app{"rolldem-sweep: runs a scene (rolldem-SCENE) over the cartesian product of --set values, "
               "each run a separate process in its own folder DIR/KEY=VALUE,...; rerunning skips "
               "finished runs. Also: rolldem-sweep collect DIR.",
               kProgram};
  std::string scene;
  app.add_option("SCENE", scene, "scene name: panel runs rolldem-panel, slope rolldem-slope")->required();
  std::vector<std::string> sets;
  app.add_option("--set", sets,
                 "KEY=V1,V2,... or KEY=start:stop:count (both ends); KEY is a configuration key, the "
                 "flag without dashes with '_' for '-' (k_s for --k-s)")
      ->required()->allow_extra_args(false);
  int jobs = 1;
  app.add_option("--jobs", jobs, "runs at once")->check(CLI::Range(1, 1024))->capture_default_str();
  std::string out_text;
  app.add_option("--out", out_text, "folder of the run folders and summary.csv (default: out/sweep-SCENE)");
  std::string executable;
  app.add_option("--executable", executable, "the scene executable (default: rolldem-SCENE beside rolldem-sweep)");
  std::string emit;
  app.add_option("--emit-jobs", emit,
                 "write the unfinished runs to this file (- for stdout) as one shell command per line, for GNU "
                 "parallel or a Slurm array, instead of running them");
  bool run_pictures = false;
  app.add_flag("--run-pictures", run_pictures,
               "let every run draw its own charts too (by default each run gets --no-pictures)");
  bool no_summary = false;
  app.add_flag("--no-summary", no_summary, "skip summary.csv and the charts (the jobs --emit-jobs writes)");
  SummaryOptions summary;
  add_summary_flags(app, summary);
  app.footer("Arguments after -- are given to every run, e.g. -- --rate 1.0 --until 0.006.");
  if (const int code = parse_or_exit_code(app, own, argv); code >= 0) return code;

  const std::filesystem::path self = std::filesystem::canonical("/proc/self/exe");
  const std::filesystem::path scene_exe =
      executable.empty() ? self.parent_path() / ("rolldem-" + scene) : std::filesystem::path(executable);
  if (!std::filesystem::is_regular_file(scene_exe))
    return fail(scene + ": no executable " + scene_exe.string() +
                " (allowed: a scene whose rolldem-SCENE lies beside rolldem-sweep, or --executable PATH)");
  const std::filesystem::path out = out_text.empty() ? "out/sweep-" + scene : out_text;

  std::vector<SweepRun> runs;
  std::vector<std::string> configs;
  try {
    std::vector<SweepAxis> axes;
    for (const std::string& s : sets) axes.push_back(parse_axis(s));
    std::vector<std::string> run_args = extra;
    if (!run_pictures) run_args.push_back("--no-pictures");
    runs = plan_runs(scene_exe, axes, run_args, out);
    for (const SweepRun& run : runs) configs.push_back(planned_config(run));
  } catch (const std::exception& e) {
    return fail(e.what());
  }

  if (!emit.empty()) {
    std::string lines;
    for (std::size_t i : unfinished_runs(runs, configs))
      lines += job_line(self, scene, runs[i], out, executable, run_pictures, extra);
    if (emit == "-") {
      std::cout << lines;
    } else if (!(std::ofstream(emit) << lines)) {
      return fail("--emit-jobs: cannot write " + emit);
    }
    return 0;
  }

  const auto start = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out);
  const SweepOutcome outcome = run_sweep(runs, configs, jobs, stderr);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (outcome.interrupted) {
    std::fprintf(stderr, "%s: interrupted; finished runs are kept, rerun the same command to resume\n", kProgram);
    return 130;
  }
  std::fprintf(stderr, "%s: %zu runs (%zu skipped, %zu ok, %zu failed) in %.1f s with %d jobs\n", kProgram,
               runs.size(), outcome.skipped, outcome.succeeded, outcome.failed, wall, jobs);
  if (!no_summary)
    if (const int code = summarize(out, summary); code != 0) return code;
  return outcome.failed > 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "collect") return collect_main(argc - 1, argv + 1);
  return sweep_main(argc, argv);
}
