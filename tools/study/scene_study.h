// The scene level of the speed-against-accuracy study (rolldem-study scenes): each knob of
// issue 4 as real runs of rolldem-panel and rolldem-slope, every run compared with a converged
// reference run of the same scene (small dt, slow loading) and timed against the default run.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rolldem {

// One run of the matrix.
struct StudyRun {
  std::string scene;               // "panel" or "slope"
  std::string knob;                // what it varies ("dt_safety", "rate", ...); "default", "reference"
  std::string value;               // the knob's value, as given to its flag
  std::vector<std::string> flags;  // the scene's flags for it, beyond the scene's base flags
  bool speed_only = false;         // results must not change (skin, threads): compared with the default
  std::string label() const;       // "knob=value" (or the knob alone), the run's folder name
};

struct StudyMatrix {
  std::string scene;
  std::vector<std::string> base_flags;  // every run of the scene: window, --threads 1, --no-pictures
  // runs[0]: the reference (slow loading, small dt); runs[1]: the default; runs[2]:
  // quality=reference (the default loading at the small dt), the numerical reference.
  std::vector<StudyRun> runs;
};

// `quick`: the panel to 6 mm instead of 3.6 cm and fewer points per knob.
StudyMatrix panel_study_matrix(bool quick);
StudyMatrix slope_study_matrix(bool quick);

// The matrix with only the runs of `knobs`, besides the three every comparison needs.
StudyMatrix restricted_to(const StudyMatrix& matrix, const std::vector<std::string>& knobs);

// The run's flags: the matrix's base flags, less those the run sets itself, then the run's.
std::vector<std::string> study_run_flags(const StudyMatrix& matrix, const StudyRun& run);

// A load-displacement curve (load.csv's displacement and load columns), m and N.
struct LoadCurve {
  std::vector<double> displacement, load;
};
LoadCurve read_load_curve(const std::filesystem::path& load_csv);

// The relative L2 error of `run` against `reference` on the reference's rows within the range
// both cover, the run linearly interpolated: sqrt(sum (F - F_ref)^2 / sum F_ref^2). NaN when
// they share fewer than two rows.
double load_curve_error(const LoadCurve& run, const LoadCurve& reference);

struct Peak {
  double load = 0.0, displacement = 0.0;  // N, m
};
Peak peak_of(const LoadCurve& curve);  // the first largest load

// sqrt(sum (a - b)^2 / sum b^2) over grains (same grains, same order); NaN if sizes differ.
double field_error(const std::vector<double>& field, const std::vector<double>& reference);

// A number field of a flat JSON object (run.json), NaN when absent.
double json_number_field(const std::string& json, const std::string& key);

// One run against a reference run: the errors of its load curve, peak and strain field.
struct Comparison {
  double load_error = 0.0;         // relative L2 of the load curve, -
  double peak_load_error = 0.0, peak_displacement_error = 0.0;  // relative, -
  double field_at = 0.0;           // displacement of the effective-strain comparison, m
  double field_error = 0.0;        // relative L2 of the effective strain there, -
};
Comparison compare_runs(const std::filesystem::path& run, const std::filesystem::path& reference);

// One row of scenes.csv.
struct StudyRow {
  StudyRun run;
  int exit_code = -1;              // -1: not run or unfinished
  double wall_seconds = 0.0;       // whole process, s
  double steps = 0.0, dt = 0.0;    // -, s
  double particle_steps_per_second = 0.0;
  double speedup = 0.0;            // the default run's wall time over this one's, -
  Peak peak;
  Comparison slow;                 // against the reference: slow loading, small dt
  Comparison same_rate;            // against quality=reference: the scene's rate, small dt
  std::string identical;           // speed-only runs: "yes"/"no" (load.csv byte for byte as the default's)
};

// Evaluates every run of `matrix` whose folder is below `dir/<scene>/`.
std::vector<StudyRow> evaluate_study(const StudyMatrix& matrix, const std::filesystem::path& dir);

extern const char* const kStudyCsvHeader;
std::string study_csv_line(const StudyRow& row);

}  // namespace rolldem
