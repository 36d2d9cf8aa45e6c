#include "scene_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "relative_error.h"
#include "run_files.h"
#include "run_status.h"

namespace rolldem {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A knob's runs: --flag value for each value.
void add_knob(StudyMatrix& m, const std::string& knob, const std::string& flag,
              const std::vector<std::string>& values, bool speed_only = false) {
  for (const std::string& v : values) m.runs.push_back({m.scene, knob, v, {flag, v}, speed_only});
}

void add_switch(StudyMatrix& m, const std::string& knob, const std::string& flag) {
  m.runs.push_back({m.scene, knob, "on", {flag}, false});
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Linear interpolation of the curve at u (inside its range).
double load_at(const LoadCurve& c, double u) {
  const auto hi = std::lower_bound(c.displacement.begin(), c.displacement.end(), u);
  if (hi == c.displacement.begin()) return c.load.front();
  if (hi == c.displacement.end()) return c.load.back();
  const std::size_t j = hi - c.displacement.begin(), i = j - 1;
  const double span = c.displacement[j] - c.displacement[i];
  const double w = span > 0.0 ? (u - c.displacement[i]) / span : 1.0;
  return (1.0 - w) * c.load[i] + w * c.load[j];
}

std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

std::string StudyRun::label() const { return value.empty() ? knob : knob + "=" + value; }

// The panel: S.G., case C, the paper's reading (the default scene). Reference: a third of the
// default rate and half the default dt. Every run on one thread, so that wall times compare.
StudyMatrix panel_study_matrix(bool quick) {
  StudyMatrix m;
  m.scene = "panel";
  m.base_flags = {"--threads", "1", "--no-pictures"};
  if (quick) m.base_flags.insert(m.base_flags.end(), {"--until", "0.006", "--snapshots", "0.003,0.006"});
  m.runs.push_back({m.scene, "reference", "", {"--rate", "0.1", "--quality", "reference"}, false});
  m.runs.push_back({m.scene, "default", "", {}, false});
  add_knob(m, "quality", "--quality", {"reference", "preview"});
  add_knob(m, "dt_safety", "--dt-safety", quick ? std::vector<std::string>{"0.95"} : std::vector<std::string>{"0.2", "0.6", "0.95"});
  add_knob(m, "rate", "--rate", quick ? std::vector<std::string>{"0.1", "1"} : std::vector<std::string>{"0.03", "0.1", "1", "3"});
  add_knob(m, "mass_scale", "--mass-scale", {"4", "100"});
  add_knob(m, "normal_law", "--normal-law", {"linear"});
  add_knob(m, "rolling_force", "--rolling-force", {"torque"});
  add_knob(m, "rolling", "--rolling", {"none", "A", "B"});
  add_switch(m, "float32_positions", "--float32-positions");
  add_knob(m, "integrator", "--integrator", {"velocity-verlet", "euler"});
  add_knob(m, "skin", "--skin", quick ? std::vector<std::string>{"1"} : std::vector<std::string>{"0.1", "1"}, true);
  add_knob(m, "threads", "--threads", {"2"}, true);
  return m;
}

// The slope: landslide (Table II, gravity, the paper's 0.69 m/s). Reference: a third of the
// rate and half the default dt.
StudyMatrix slope_study_matrix(bool quick) {
  StudyMatrix m;
  m.scene = "slope";
  m.base_flags = {"--mode", "landslide", "--threads", "1", "--no-pictures"};
  m.runs.push_back({m.scene, "reference", "", {"--rate", "0.23", "--quality", "reference"}, false});
  m.runs.push_back({m.scene, "default", "", {}, false});
  add_knob(m, "quality", "--quality", {"reference", "preview"});
  add_knob(m, "dt_safety", "--dt-safety", quick ? std::vector<std::string>{"0.95"} : std::vector<std::string>{"0.2", "0.95"});
  add_knob(m, "rate", "--rate", quick ? std::vector<std::string>{"2.07"} : std::vector<std::string>{"0.23", "2.07"});
  add_knob(m, "mass_scale", "--mass-scale", {"4", "100"});
  add_knob(m, "normal_law", "--normal-law", {"linear"});
  add_knob(m, "rolling_force", "--rolling-force", {"torque"});
  add_switch(m, "float32_positions", "--float32-positions");
  add_knob(m, "integrator", "--integrator", {"velocity-verlet", "euler"});
  add_knob(m, "skin", "--skin", {"1"}, true);
  add_knob(m, "threads", "--threads", {"2"}, true);
  return m;
}

StudyMatrix restricted_to(const StudyMatrix& matrix, const std::vector<std::string>& knobs) {
  StudyMatrix out = matrix;
  out.runs.assign(matrix.runs.begin(), matrix.runs.begin() + 3);
  for (auto r = matrix.runs.begin() + 3; r != matrix.runs.end(); ++r)
    if (std::find(knobs.begin(), knobs.end(), r->knob) != knobs.end()) out.runs.push_back(*r);
  return out;
}

std::vector<std::string> study_run_flags(const StudyMatrix& m, const StudyRun& run) {
  auto is_flag = [](const std::string& t) { return t.rfind("--", 0) == 0; };
  std::vector<std::string> out;
  for (std::size_t i = 0; i < m.base_flags.size(); ++i) {
    const std::string& flag = m.base_flags[i];
    const bool has_value = i + 1 < m.base_flags.size() && !is_flag(m.base_flags[i + 1]);
    const bool overridden = std::find(run.flags.begin(), run.flags.end(), flag) != run.flags.end();
    if (!overridden) {
      out.push_back(flag);
      if (has_value) out.push_back(m.base_flags[i + 1]);
    }
    if (has_value) ++i;
  }
  out.insert(out.end(), run.flags.begin(), run.flags.end());
  return out;
}

LoadCurve read_load_curve(const std::filesystem::path& load_csv) {
  auto columns = read_columns(load_csv, {"displacement", "load"});
  LoadCurve c;
  c.displacement = std::move(columns["displacement"]);
  c.load = std::move(columns["load"]);
  if (c.load.size() != c.displacement.size()) return {};
  return c;
}

double load_curve_error(const LoadCurve& run, const LoadCurve& reference) {
  if (run.displacement.size() < 2 || reference.displacement.size() < 2) return kNaN;
  const double end = std::min(run.displacement.back(), reference.displacement.back());
  const double start = std::max(run.displacement.front(), reference.displacement.front());
  double difference = 0.0, norm = 0.0;
  std::size_t rows = 0;
  for (std::size_t i = 0; i < reference.displacement.size(); ++i) {
    const double u = reference.displacement[i];
    if (u < start || u > end) continue;
    const double d = load_at(run, u) - reference.load[i];
    difference += d * d;
    norm += reference.load[i] * reference.load[i];
    ++rows;
  }
  return rows >= 2 && norm > 0.0 ? std::sqrt(difference / norm) : kNaN;
}

Peak peak_of(const LoadCurve& c) {
  Peak p;
  for (std::size_t i = 0; i < c.load.size(); ++i)
    if (i == 0 || c.load[i] > p.load) p = {c.load[i], c.displacement[i]};
  return p;
}

double field_error(const std::vector<double>& field, const std::vector<double>& reference) {
  if (field.size() != reference.size() || field.empty()) return kNaN;
  double difference = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < field.size(); ++i) {
    difference += (field[i] - reference[i]) * (field[i] - reference[i]);
    norm += reference[i] * reference[i];
  }
  return norm > 0.0 ? std::sqrt(difference / norm) : kNaN;
}

double json_number_field(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\":";
  const std::size_t at = json.find(quoted);
  if (at == std::string::npos) return kNaN;
  const char* begin = json.c_str() + at + quoted.size();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  return end == begin ? kNaN : v;
}

Comparison compare_runs(const std::filesystem::path& run, const std::filesystem::path& reference) {
  Comparison c;
  const LoadCurve mine = read_load_curve(run / "load.csv");
  const LoadCurve theirs = read_load_curve(reference / "load.csv");
  const Peak peak = peak_of(mine), reference_peak = peak_of(theirs);
  c.load_error = load_curve_error(mine, theirs);
  c.peak_load_error = mine.load.empty() ? kNaN : relative_error(peak.load, reference_peak.load);
  c.peak_displacement_error = mine.load.empty() ? kNaN : relative_error(peak.displacement, reference_peak.displacement);
  // The effective strain at the largest displacement both runs have a snapshot of.
  c.field_at = c.field_error = kNaN;
  const auto snapshots = snapshot_files(run), reference_snapshots = snapshot_files(reference);
  for (auto it = snapshots.rbegin(); it != snapshots.rend(); ++it) {
    const auto there = reference_snapshots.find(it->first);
    if (there == reference_snapshots.end()) continue;
    auto field = read_columns(it->second, {"effective_strain"});
    auto reference_field = read_columns(there->second, {"effective_strain"});
    c.field_at = it->first;
    c.field_error = field_error(field["effective_strain"], reference_field["effective_strain"]);
    break;
  }
  return c;
}

std::vector<StudyRow> evaluate_study(const StudyMatrix& matrix, const std::filesystem::path& dir) {
  auto folder_of = [&](const StudyRun& r) { return dir / matrix.scene / r.label(); };
  const std::string default_load = read_text(folder_of(matrix.runs.at(1)) / "load.csv");
  const auto default_status = read_run_status(folder_of(matrix.runs.at(1)));
  std::vector<StudyRow> rows;
  for (const StudyRun& run : matrix.runs) {
    StudyRow row;
    row.run = run;
    const std::filesystem::path folder = folder_of(run);
    if (const auto status = read_run_status(folder)) {
      row.exit_code = status->exit_code;
      row.wall_seconds = status->wall_seconds;
      if (default_status && status->wall_seconds > 0.0)
        row.speedup = default_status->wall_seconds / status->wall_seconds;
    }
    const std::string json = read_text(folder / "run.json");
    row.steps = json_number_field(json, "steps");
    row.dt = json_number_field(json, "dt");
    row.particle_steps_per_second = json_number_field(json, "particle_steps_per_second");
    row.peak = peak_of(read_load_curve(folder / "load.csv"));
    row.slow = compare_runs(folder, folder_of(matrix.runs.at(0)));
    row.same_rate = compare_runs(folder, folder_of(matrix.runs.at(2)));
    if (run.speed_only) row.identical = read_text(folder / "load.csv") == default_load ? "yes" : "no";
    rows.push_back(row);
  }
  return rows;
}

const char* const kStudyCsvHeader =
    "scene,knob,value,exit_code,wall_seconds,speedup,steps,dt,particle_steps_per_second,peak_load,"
    "peak_displacement,load_error,peak_load_error,peak_displacement_error,field_at,field_error,"
    "load_error_same_rate,peak_load_error_same_rate,peak_displacement_error_same_rate,"
    "field_at_same_rate,field_error_same_rate,identical_to_default,flags";

std::string study_csv_line(const StudyRow& r) {
  std::string flags;
  for (const std::string& f : r.run.flags) flags += (flags.empty() ? "" : " ") + f;
  std::string line = r.run.scene + "," + r.run.knob + "," + r.run.value + "," + std::to_string(r.exit_code);
  for (double v : {r.wall_seconds, r.speedup, r.steps, r.dt, r.particle_steps_per_second, r.peak.load,
                   r.peak.displacement}) {
    line += ',';
    line += cell(v);
  }
  for (const Comparison& c : {r.slow, r.same_rate})
    for (double v : {c.load_error, c.peak_load_error, c.peak_displacement_error, c.field_at, c.field_error}) {
      line += ',';
      line += cell(v);
    }
  return line + "," + r.identical + "," + flags;
}

}  // namespace rolldem
