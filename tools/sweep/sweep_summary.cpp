#include "sweep_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "atomic_file.h"
#include "run_files.h"
#include "run_folder.h"
#include "run_status.h"

namespace rolldem {

namespace {

std::string cell(double v) {
  if (std::isnan(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

bool value_less(const std::string& a, const std::string& b) {
  char *end_a = nullptr, *end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  if (!a.empty() && !b.empty() && *end_a == '\0' && *end_b == '\0' && x != y) return x < y;
  return a < b;
}

}  // namespace

RunSummary summarize_run(const std::filesystem::path& folder, double band_strain) {
  RunSummary s;
  s.point = parse_run_folder_name(folder.filename().string()).value_or(SweepPoint{});
  if (const std::optional<RunStatus> status = read_run_status(folder)) {
    s.exit_code = status->exit_code;
    s.wall_seconds = status->wall_seconds;
    s.status = status->exit_code == 0 ? "ok" : "failed";
  }
  auto load = read_columns(folder / "load.csv", {"displacement", "load", "dissipated"});
  const std::vector<double>& u = load["displacement"];
  const std::vector<double>& f = load["load"];
  if (!f.empty() && u.size() == f.size()) {
    const std::size_t peak = std::max_element(f.begin(), f.end()) - f.begin();
    s.peak_load = f[peak];
    s.peak_displacement = u[peak];
    s.residual_load = f.back();
  }
  if (!load["dissipated"].empty()) s.dissipated = load["dissipated"].back();
  if (const auto snapshots = snapshot_files(folder); !snapshots.empty()) {
    const auto& [displacement, file] = *snapshots.rbegin();  // the last snapshot
    auto columns = read_columns(file, {"effective_strain"});
    const std::vector<double>& strain = columns["effective_strain"];
    if (!strain.empty()) {
      s.band_snapshot = displacement;
      s.band_fraction = static_cast<double>(std::count_if(strain.begin(), strain.end(),
                                                          [&](double e) { return e > band_strain; })) /
                        static_cast<double>(strain.size());
    }
  }
  return s;
}

std::vector<std::filesystem::path> find_run_folders(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> folders;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename() == "config.toml") folders.push_back(entry.path().parent_path());
  std::sort(folders.begin(), folders.end());
  return folders;
}

std::string summary_csv(std::vector<RunSummary> rows) {
  std::vector<std::string> keys;
  for (const RunSummary& r : rows)
    for (const auto& kv : r.point)
      if (std::find(keys.begin(), keys.end(), kv.first) == keys.end()) keys.push_back(kv.first);
  auto value_of = [](const RunSummary& r, const std::string& key) {
    for (const auto& [k, v] : r.point)
      if (k == key) return v;
    return std::string();
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const RunSummary& a, const RunSummary& b) {
    for (const std::string& key : keys) {
      const std::string x = value_of(a, key), y = value_of(b, key);
      if (x != y) return value_less(x, y);
    }
    return false;
  });
  std::string csv;
  for (const std::string& key : keys) csv += key + ",";
  csv += "status,exit_code,peak_load,peak_displacement,residual_load,dissipated,band_fraction,band_snapshot,"
         "wall_seconds,folder\n";
  for (const RunSummary& r : rows) {
    for (const std::string& key : keys) csv += value_of(r, key) + ",";
    csv += r.status + "," + (r.exit_code < 0 ? "" : std::to_string(r.exit_code));
    for (double v : {r.peak_load, r.peak_displacement, r.residual_load, r.dissipated, r.band_fraction,
                     r.band_snapshot, r.wall_seconds})
      csv.append(",").append(cell(v));
    csv += ",\"" + r.folder + "\"\n";  // quoted: a folder name holds commas
  }
  return csv;
}

std::vector<RunSummary> write_summary(const std::filesystem::path& dir, double band_strain) {
  std::vector<RunSummary> rows;
  for (const std::filesystem::path& folder : find_run_folders(dir)) {
    rows.push_back(summarize_run(folder, band_strain));
    rows.back().folder = std::filesystem::relative(folder, dir).string();
  }
  write_file_atomically(dir / "summary.csv", summary_csv(rows));
  return rows;
}

}  // namespace rolldem
