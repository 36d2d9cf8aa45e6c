#include "sweep_runner.h"

#include <stdexcept>

#include "config_file.h"
#include "process_pool.h"
#include "run_folder.h"
#include "run_status.h"

namespace rolldem {

std::vector<SweepRun> plan_runs(const std::filesystem::path& executable, const std::vector<SweepAxis>& axes,
                                const std::vector<std::string>& extra, const std::filesystem::path& out) {
  std::vector<SweepRun> runs;
  for (const SweepPoint& point : cartesian_product(axes)) {
    SweepRun run{point, out / run_folder_name(point), {executable.string()}};
    run.command.insert(run.command.end(), {"--out", run.folder.string()});
    for (const auto& [key, value] : point) run.command.insert(run.command.end(), {flag_for_key(key), value});
    run.command.insert(run.command.end(), extra.begin(), extra.end());
    runs.push_back(std::move(run));
  }
  return runs;
}

std::string planned_config(const SweepRun& run) {
  std::vector<std::string> command = run.command;
  command.push_back("--print-config");
  const Captured printed = run_captured(command);
  if (printed.exit_code != 0) {
    std::string reason = printed.err.substr(0, printed.err.find('\n'));
    if (reason.empty()) reason = "exit code " + std::to_string(printed.exit_code);
    throw std::runtime_error("run " + run.folder.filename().string() + ": " + reason);
  }
  return printed.out;
}

std::vector<std::size_t> unfinished_runs(const std::vector<SweepRun>& runs, const std::vector<std::string>& configs) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!run_finished(runs[i].folder, configs[i])) todo.push_back(i);
  return todo;
}

SweepOutcome run_sweep(const std::vector<SweepRun>& runs, const std::vector<std::string>& configs, int jobs,
                       std::FILE* progress) {
  SweepOutcome outcome;
  const std::vector<std::size_t> todo = unfinished_runs(runs, configs);
  outcome.skipped = runs.size() - todo.size();
  if (outcome.skipped > 0)
    std::fprintf(progress, "rolldem-sweep: %zu of %zu runs already finished, skipped\n", outcome.skipped, runs.size());
  std::vector<Job> pending;
  for (std::size_t i : todo) {
    std::filesystem::remove_all(runs[i].folder);
    std::filesystem::create_directories(runs[i].folder);
    pending.push_back({runs[i].command, runs[i].folder / "log.txt"});
  }
  std::size_t ended = 0;
  outcome.interrupted = !run_jobs(pending, jobs, [&](std::size_t j, const JobResult& result) {
    const SweepRun& run = runs[todo[j]];
    write_run_status(run.folder, {result.exit_code, result.wall_seconds}, run.command);
    ++(result.exit_code == 0 ? outcome.succeeded : outcome.failed);
    std::fprintf(progress, "rolldem-sweep: [%zu/%zu] %s: %s in %.1f s\n", ++ended, todo.size(),
                 run.folder.filename().c_str(),
                 result.exit_code == 0 ? "ok" : ("exit code " + std::to_string(result.exit_code) + ", see log.txt").c_str(),
                 result.wall_seconds);
  });
  return outcome;
}

}  // namespace rolldem
