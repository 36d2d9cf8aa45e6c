#include "scene_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "atomic_file.h"
#include "checkpoint.h"
#include "config_file.h"
#include "nominal_strain.h"
#include "plot_script.h"
#include "progress.h"
#include "stop_signal.h"
#include "vtk_writer.h"

namespace rolldem {

namespace {

std::string format(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// A gap below this fraction of the radius sum counts as a contact of the initial network.
constexpr double kNearContact = 1e-2;

// Pairs touching now (to within a relative gap `tolerance`), taken as closed contacts.
PairList touching_pairs(const Simulation& sim, double tolerance) {
  PairList out;
  const Grains& g = sim.grains;
  for (const PairKey& key : sim.contacts().keys) {
    if (key.is_wall()) continue;
    const double d = std::hypot(g.x[key.a] - g.x[key.b], g.y[key.a] - g.y[key.b]);
    if (d <= (g.r[key.a] + g.r[key.b]) * (1.0 + tolerance)) out.push_back(key);
  }
  return out;
}

struct Timestep {  // how dt was chosen, for run.json and messages
  double dt = 0.0;
  std::string rule;
  StabilityEstimate estimate;
  std::string warning;
  double c_theta_given = 0.0, c_theta_used = 0.0;  // N m s/rad
};

// The largest rolling-moment dashpot the leapfrog carries at dt, by Jury's criterion
// h^2 lambda_K + 2 h lambda_C <= 4 eta with the moment dashpot's share of lambda_C scaled.
// lambda_C is linear in the dashpot coefficients, and the moment dashpot dominates it when
// this matters, so one rescaling and a check suffice.
double stable_c_theta(const Simulation& sim, double dt, const StabilityEstimate& e) {
  constexpr double eta = 0.9;
  const double budget = (4.0 * eta - dt * dt * e.lambda_stiffness) / (2.0 * dt) - e.lambda_damping_uncapped;
  const double other = e.lambda_damping - e.lambda_damping_uncapped;
  if (other <= budget) return sim.grain_contact.c_theta;
  // Near the springs' own limit (dt above ~0.9 of it) there is no room left for it at all.
  if (budget <= 0.0) return 0.0;
  return sim.grain_contact.c_theta * budget / other;
}

Timestep choose_dt(Simulation& sim, const SceneRunOptions& o) {
  Timestep t;
  // Pairs within 1% of touching count as contacts: a random packing starts with micron gaps.
  const PairList touching = touching_pairs(sim, kNearContact);
  t.estimate = sim.stability(touching);
  t.c_theta_given = t.c_theta_used = sim.grain_contact.c_theta;
  if (o.dt > 0.0) {
    t.dt = o.dt;
    t.rule = "given";
  } else if (o.dt_rule == "paper") {
    t.dt = t.estimate.dt_paper_eq38;
    t.rule = "paper eq. 38: 0.75 min sqrt(m/k_n)";
  } else {
    t.dt = o.dt_safety * t.estimate.dt_uncapped;
    t.rule = format("auto: %.3g x the limit of springs and normal dashpots", o.dt_safety);
  }
  // The clamp is what the scheme carries at the default dt, or at dt if that is larger, so that
  // a smaller step (a lower --dt-safety) refines the same model instead of a stiffer dashpot.
  const double clamp_dt = std::max(t.dt, kDefaultDtSafety * t.estimate.dt_uncapped);
  if (clamp_dt > t.estimate.dt_critical && o.moment_dashpot == "clamp" && sim.grain_contact.c_theta > 0.0) {
    t.c_theta_used = stable_c_theta(sim, clamp_dt, t.estimate);
    sim.grain_contact.c_theta = sim.wall_contact.c_theta = t.c_theta_used;
    const StabilityEstimate before_clamp = t.estimate;
    t.estimate = sim.stability(touching, &before_clamp);
    if (t.c_theta_used < t.c_theta_given) {
      char b[300];
      std::snprintf(b, sizeof b,
                    "c_theta %.4g N m s/rad is beyond its explicit limit at dt %.4g s; clamped to "
                    "%.4g (--moment-dashpot paper keeps it)",
                    t.c_theta_given, clamp_dt, t.c_theta_used);
      t.warning = b;
    }
  }
  if (t.dt > t.estimate.dt_critical) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "dt %.4g s exceeds the linear stability limit %.4g s (limited by %s): "
                  "dashpots inside a Coulomb cap saturate at it and alternate sign (their "
                  "amplitude is bounded, the energy they create grows with the run); "
                  "springs and normal dashpot are stable below %.4g s",
                  t.dt, t.estimate.dt_critical, t.estimate.limited_by.c_str(),
                  t.estimate.dt_uncapped);
    t.warning += (t.warning.empty() ? "" : "; ") + std::string(b);
  }
  if (o.integrator == Integrator::euler)
    t.warning += std::string(t.warning.empty() ? "" : "; ") +
                 "--integrator euler is unstable at any dt (the limit above is the leapfrog's)";
  return t;
}

// A number for JSON, which has no infinity (a limit without dashpots is infinite): null.
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string snapshot_name(double displacement) {
  return format("snapshot-%.1fmm", displacement * 1e3);
}

// Where the grains were when loading began: the origin of snapshot displacements and rotations.
struct ReferencePositions {
  std::vector<double> x, y, theta;  // m, m, rad (copies of the grains' fields)
};

void write_snapshot(const std::filesystem::path& dir, double displacement, const Grains& g,
                    const ReferencePositions& reference, const StrainReference& strain_ref) {
  const GrainStrains strain = nominal_strains(g, strain_ref);
  std::vector<double> moved(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    moved[i] = std::hypot(g.x[i] - reference.x[i], g.y[i] - reference.y[i]);
  std::string csv = "id,x,y,r,theta,omega,effective_strain,volumetric_strain,rotation,displacement\n";
  char line[320];
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::snprintf(line, sizeof line, "%zu,%.10g,%.10g,%.6g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g\n", i,
                  g.x[i], g.y[i], g.r[i], g.theta[i], g.omega[i], strain.effective[i],
                  strain.volumetric[i], g.theta[i] - reference.theta[i], moved[i]);
    csv += line;
  }
  const std::string name = snapshot_name(displacement);
  write_file_atomically(dir / (name + ".csv"), csv);
  std::vector<double> rotation(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) rotation[i] = g.theta[i] - reference.theta[i];
  write_grains_vtk(dir / (name + ".vtk"), g,
                   {{"effective_strain", &strain.effective},
                    {"volumetric_strain", &strain.volumetric},
                    {"rotation", &rotation},
                    {"displacement", &moved}},
                   name);
}

// The configuration at the start of loading (the strains' and displacements' reference), for
// tools that compare snapshots with it.
void write_reference(const std::filesystem::path& dir, const Grains& g) {
  std::string csv = "id,x,y,r,theta\n";
  char line[160];
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::snprintf(line, sizeof line, "%zu,%.10g,%.10g,%.6g,%.8g\n", i, g.x[i], g.y[i], g.r[i], g.theta[i]);
    csv += line;
  }
  write_file_atomically(dir / "reference.csv", csv);
}

// A grain thrown out of the assembly is physics (an elastic panel that buckles releases its
// energy as flying grains); a grain farther from its start than the energy put in could have
// carried it is a blow-up. With all the energy E in the grain of mass m, its speed stays below
// sqrt(2 E / m), so by time t it is within L + t sqrt(2 E_max / m) of where it started (L: the
// assembly's size, a margin for the initial arrangement).
struct EnergyReach {
  double assembly_size = 0.0;  // m
  double start_time = 0.0;     // s
  double energy_max = 0.0;     // largest energy put in so far, J
};

EnergyReach energy_reach_of(const Simulation& sim) {
  const Grains& g = sim.grains;
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (std::size_t i = 0; i < g.size(); ++i) {
    x_lo = std::min(x_lo, g.x[i]);
    x_hi = std::max(x_hi, g.x[i]);
    y_lo = std::min(y_lo, g.y[i]);
    y_hi = std::max(y_hi, g.y[i]);
  }
  return {std::max(x_hi - x_lo, y_hi - y_lo), sim.time(), 0.0};
}

// Everything the run loop carries from step to step: with the simulation, what a checkpoint
// holds, so that a restarted run writes the very rows an uninterrupted one would.
struct RunState {
  std::vector<std::string> identity;  // "name=value" of what shapes the results
  Timestep timestep;
  ReferencePositions reference;
  StrainReference strain_ref;
  EnergyReach reach;
  double initial_energy = 0.0;        // kinetic + stored at the start, J
  double initial_balance = 0.0;       // the ledger's balance at the start, J
  std::string load_csv;               // header and the rows so far
  double next_row = 0.0;              // displacement of the next row, m
  double load_sum = 0.0;              // N, over the steps since the last row
  std::int64_t load_count = 0;
  std::uint64_t rows = 0;
  std::uint64_t next_snapshot = 0;    // index into the sorted snapshots
  double peak_load = 0.0, peak_displacement = 0.0;  // N, m
  std::vector<double> scene_state;    // SceneRunOptions::scene_state's values
};

template <typename A, Same<Timestep> T>
void io(A& a, T& t) {
  a(t.dt, t.rule, t.estimate, t.warning, t.c_theta_given, t.c_theta_used);
}
template <typename A, Same<ReferencePositions> T>
void io(A& a, T& r) {
  a(r.x, r.y, r.theta);
}
template <typename A, Same<EnergyReach> T>
void io(A& a, T& r) {
  a(r.assembly_size, r.start_time, r.energy_max);
}
template <typename A, Same<RunState> T>
void io(A& a, T& s) {
  a(s.identity, s.timestep, s.reference, s.strain_ref, s.reach, s.initial_energy, s.initial_balance,
    s.load_csv,
    s.next_row, s.load_sum, s.load_count, s.rows, s.next_snapshot, s.peak_load,
    s.peak_displacement, s.scene_state);
}

std::vector<double> sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// What a restart must find as it was.
std::vector<std::string> run_identity(const SceneRunOptions& o, const std::string& scene_name) {
  std::vector<std::string> out{"scene=" + scene_name};
  for (const auto& [name, value] : o.parameters) out.push_back(name + "=" + value);
  std::string snapshots;
  for (double s : sorted(o.snapshots)) {
    if (!snapshots.empty()) snapshots += ',';
    snapshots += exact_number(s);
  }
  for (const std::string& entry :
       {"dt=" + exact_number(o.dt), "dt_rule=" + o.dt_rule, "dt_safety=" + exact_number(o.dt_safety),
        "moment_dashpot=" + o.moment_dashpot, "integrator=" + std::string(integrator_name(o.integrator)),
        "load_interval=" + exact_number(o.load_interval),
        "mass_scale=" + exact_number(o.mass_scale),
        std::string("float32_positions=") + (o.float32_positions ? "yes" : "no"),
        "snapshots=" + snapshots})
    out.push_back(entry);
  return out;
}

// Density scaling (SceneRunOptions::mass_scale): inertia times `scale`, weights kept.
void scale_masses(Simulation& sim, double scale) {
  for (double& m : sim.grains.m) m *= scale;
  for (double& inertia : sim.grains.I) inertia *= scale;
  for (Footing& f : sim.footings) f.inertia *= scale;
  sim.body_force.magnitude /= scale;
  sim.body_force.ramp_rate /= scale;
}

// Rounds the positions to the nearest float32 (SceneRunOptions::float32_positions).
void round_positions_to_float(Grains& g) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.x[i] = static_cast<float>(g.x[i]);
    g.y[i] = static_cast<float>(g.y[i]);
  }
}

// A fresh run's state, or throws std::runtime_error with why the scene cannot be loaded (its
// before_loading hook failed).
RunState fresh_state(Simulation& sim, const SceneProbe& probe, const SceneRunOptions& o,
                     const std::string& scene_name) {
  RunState st;
  st.identity = run_identity(o, scene_name);
  if (o.mass_scale != 1.0) scale_masses(sim, o.mass_scale);
  sim.update_pairs();
  st.timestep = choose_dt(sim, o);
  sim.dt = st.timestep.dt;
  if (!st.timestep.warning.empty())
    std::fprintf(stderr, "%s: note: %s\n", scene_name.c_str(), st.timestep.warning.c_str());
  if (o.before_loading && std::isfinite(sim.dt))
    if (const std::string why = o.before_loading(sim); !why.empty()) throw std::runtime_error(why);
  st.strain_ref = strain_reference(sim.grains, touching_pairs(sim, kNearContact), kNearContact);
  st.reference = {sim.grains.x.values(), sim.grains.y.values(), sim.grains.theta.values()};
  write_reference(o.out, sim.grains);
  st.reach = energy_reach_of(sim);
  const EnergyLedger e0 = sim.energy();
  st.initial_energy = e0.kinetic + e0.stored;
  st.initial_balance = e0.balance();
  st.load_csv =
      "displacement,load,load_bottom,kinetic,stored,dissipated,boundary_work,"
      "rolling_force_work,contacts,sliding_fraction,mean_abs_rotation";
  for (const auto& column : probe.columns) st.load_csv += "," + column.first;
  st.load_csv += "\n";
  st.next_row = o.load_interval;
  return st;
}

// The run state of the checkpoint `o.restart`, its simulation restored into `sim`; throws
// CheckpointError when it is not one this run can continue.
RunState restarted_state(Simulation& sim, const SceneRunOptions& o, const std::string& scene_name) {
  CheckpointReader reader = CheckpointReader::open(o.restart);
  read_simulation(reader, sim);
  RunState st;
  reader(st);
  reader.finish();
  const std::vector<std::string> here = run_identity(o, scene_name);
  for (std::size_t k = 0; k < std::max(here.size(), st.identity.size()); ++k) {
    const std::string there = k < st.identity.size() ? st.identity[k] : "(nothing)";
    const std::string now = k < here.size() ? here[k] : "(nothing)";
    if (there != now)
      reader.refuse("written by a run with " + there + ", this one has " + now +
                    " (allowed: the same scene flags, dt flags, --load-interval and --snapshots)");
  }
  if (st.scene_state.size() != o.scene_state.size())
    reader.refuse("holds " + std::to_string(st.scene_state.size()) + " scene values, this scene has " +
                  std::to_string(o.scene_state.size()));
  for (std::size_t k = 0; k < st.scene_state.size(); ++k) *o.scene_state[k] = st.scene_state[k];
  return st;
}

// Refreshes st.scene_state from the scene's values first.
void write_checkpoint(const std::filesystem::path& path, const Simulation& sim, RunState& st,
                      const SceneRunOptions& o) {
  st.scene_state.clear();
  for (const double* value : o.scene_state) st.scene_state.push_back(*value);
  CheckpointWriter w;
  write_simulation(w, sim);
  w(st);
  write_file_atomically(path, w.file());
}

// Appends the row of load.csv for the steps since the last one; also checks the run's health:
// returns what went wrong (non-finite state, runaway kinetic energy, a grain gone), or "".
std::string add_load_row(const Simulation& sim, const SceneProbe& probe,
                         const SceneRunOptions& o, double u, RunState& st) {
  const EnergyLedger e = sim.energy();
  const double load = st.load_sum / static_cast<double>(st.load_count);
  st.load_sum = 0.0;
  st.load_count = 0;
  double abs_rotation = 0.0;
  for (double th : sim.grains.theta) abs_rotation += std::abs(th);
  abs_rotation /= static_cast<double>(sim.grains.size());
  const StepStats& s = sim.last_step();
  char line[512];
  std::snprintf(line, sizeof line, "%.8g,%.8g,%.8g,%.6g,%.6g,%.6g,%.6g,%.6g,%zu,%.5f,%.6g", u,
                load, s.plate_load_bottom, e.kinetic, e.stored, e.dissipated, e.boundary_work,
                e.rolling_force_work, s.active_contacts,
                s.active_contacts ? double(s.sliding_contacts) / s.active_contacts : 0.0,
                abs_rotation);
  st.load_csv += line;
  for (const auto& column : probe.columns) {
    std::snprintf(line, sizeof line, ",%.8g", column.second());
    st.load_csv += line;
  }
  st.load_csv += "\n";
  if (load > st.peak_load) {
    st.peak_load = load;
    st.peak_displacement = u;
  }
  ++st.rows;
  // Instability: non-finite state, kinetic energy beyond all the work put in, a grain beyond
  // the energy's reach, or (where the scene asks) an energy balance off by more than
  // balance_limit of the work put in.
  const double input = std::abs(e.boundary_work) + std::abs(e.external_work) +
                       std::abs(e.rolling_force_work) + st.initial_energy;
  st.reach.energy_max = std::max(st.reach.energy_max, input);
  const double t = sim.time() - st.reach.start_time;
  long gone = -1;
  for (std::size_t i = 0; i < sim.grains.size() && gone < 0; ++i) {
    const double reach =
        st.reach.assembly_size + t * std::sqrt(2.0 * st.reach.energy_max / sim.grains.m[i]);
    const double dx = sim.grains.x[i] - st.reference.x[i], dy = sim.grains.y[i] - st.reference.y[i];
    if (!(dx * dx + dy * dy <= reach * reach)) gone = static_cast<long>(i);
  }
  const bool unbalanced = o.balance_limit > 0.0 &&
                          std::abs(e.balance() - st.initial_balance) > o.balance_limit * input;
  std::string what;
  if (!std::isfinite(e.kinetic) || !std::isfinite(load)) what = "non-finite state";
  else if (gone >= 0) what = "grain " + std::to_string(gone) + " is farther than the work put in can carry it";
  else if (e.kinetic > 2.0 * input + 1e-9) what = "kinetic energy exceeds the work put in";
  else if (unbalanced)
    what = "the energy balance is off by more than " + format("%g", o.balance_limit) +
           " times the work put in";
  if (what.empty()) return what;
  char b[400];
  std::snprintf(b, sizeof b,
                "unstable at step %lld (displacement %.4g m): %s; dt %.4g s, the stability "
                "estimate recommends dt <= %.4g s (springs and normal dashpots)",
                static_cast<long long>(sim.step_count()), u, what.c_str(), sim.dt,
                st.timestep.estimate.dt_uncapped);
  return b;
}

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string run_json(const Simulation& sim, const SceneRunOptions& o, const RunState& st,
                     const SceneRunResult& result, const std::string& scene_name,
                     const std::string& status) {
  const StabilityEstimate& e = st.timestep.estimate;
  std::string parameters;
  for (const auto& [name, value] : o.parameters)
    parameters += (parameters.empty() ? "" : ", ") + json_string(name) + ": " + value;
  std::ostringstream json;
  json << "{\n  \"scene\": \"" << scene_name << "\",\n  \"rolldem_version\": \"0.1.0\",\n"
       << "  \"parameters\": {" << parameters << "},\n  \"until\": " << o.until << ",\n"
       << "  \"dt\": " << sim.dt << ",\n  \"dt_rule\": \"" << st.timestep.rule << "\",\n"
       << "  \"threads\": " << sim.threads << ",\n"
       << "  \"integrator\": \"" << integrator_name(sim.integrator) << "\",\n"
       << "  \"skin\": " << sim.broad_phase().skin() << ",\n"
       << "  \"mass_scale\": " << o.mass_scale << ",\n"
       << "  \"float32_positions\": " << (o.float32_positions ? "true" : "false") << ",\n"
       << "  \"stability\": {\"dt_critical\": " << json_number(e.dt_critical)
       << ", \"limited_by\": \"" << e.limited_by << "\", \"dt_springs_only\": "
       << json_number(e.dt_springs_only) << ", \"dt_uncapped\": " << json_number(e.dt_uncapped)
       << ", \"dt_dashpots_only\": " << json_number(e.dt_dashpots_only)
       << ", \"dt_paper_eq38\": " << json_number(e.dt_paper_eq38) << "},\n"
       << "  \"warning\": " << json_string(st.timestep.warning) << ",\n"
       << "  \"c_theta_given\": " << st.timestep.c_theta_given << ",\n  \"c_theta_used\": "
       << st.timestep.c_theta_used << ",\n"
       << "  \"grains\": " << sim.grains.size() << ",\n  \"steps\": " << result.steps << ",\n"
       << "  \"restarted_from\": " << json_string(o.restart.string()) << ",\n"
       << "  \"wall_seconds\": " << result.wall_seconds << ",\n"
       << "  \"particle_steps_per_second\": "
       << double(result.steps_run) * double(sim.grains.size()) / std::max(result.wall_seconds, 1e-9)
       << ",\n"
       << "  \"peak_load\": " << result.peak_load << ",\n  \"peak_displacement\": "
       << result.peak_displacement << ",\n  \"status\": " << json_string(status) << "\n}\n";
  return json.str();
}

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& out) {
  return out / "checkpoint.bin";
}

SceneRunResult run_scene(Simulation& sim, const SceneProbe& probe, const SceneRunOptions& o,
                         const std::string& scene_name) {
  SceneRunResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  try {
    std::filesystem::create_directories(o.out);
    if (!o.config_toml.empty()) write_file_atomically(o.out / "config.toml", o.config_toml);
  } catch (const std::exception& ex) {
    result.exit_code = 4;
    result.message = ex.what();
    return result;
  }
  sim.integrator = o.integrator;
  RunState st;
  try {
    st = o.restart.empty() ? fresh_state(sim, probe, o, scene_name)
                           : restarted_state(sim, o, scene_name);
  } catch (const CheckpointError& e) {
    result.exit_code = 2;
    result.message = "--restart: " + std::string(e.what());
    return result;
  } catch (const std::runtime_error& e) {  // the scene could not be brought to loading
    result.exit_code = 3;
    result.message = e.what();
    return result;
  }
  result.dt = sim.dt;
  if (!std::isfinite(sim.dt)) {
    result.exit_code = 2;
    result.message = "no contact in the initial configuration to estimate a time step from (give --dt)";
    return result;
  }

  const std::int64_t first_step = sim.step_count();
  const std::vector<double> snapshots = sorted(o.snapshots);
  ProgressMeter progress("steps", o.progress && ProgressMeter::stderr_is_terminal());
  auto done = [&] {
    return o.steps > 0 ? sim.step_count() >= o.steps : probe.displacement() >= o.until - 1e-15;
  };
  // Periodic checkpoints fall on multiples of checkpoint_every (of displacement or steps).
  auto checkpoint_measure = [&] {
    return o.checkpoint_in_steps ? static_cast<double>(sim.step_count()) : probe.displacement();
  };
  double next_checkpoint =
      o.checkpoint_every > 0.0
          ? (std::floor(checkpoint_measure() / o.checkpoint_every + 1e-9) + 1.0) * o.checkpoint_every
          : std::numeric_limits<double>::infinity();
  const std::filesystem::path checkpoint = checkpoint_path(o.out);
  std::string failure;
  int signal = 0;
  RunState closing;  // st and the last, partial row
  try {
    std::filesystem::create_directories(o.out);
    const StopSignals stop;
    while (!done()) {
      sim.step();
      if (o.float32_positions) round_positions_to_float(sim.grains);
      st.load_sum += probe.load();
      ++st.load_count;
      const double u = probe.displacement();
      if (u >= st.next_row - 1e-15) {
        failure = add_load_row(sim, probe, o, u, st);
        if (st.rows % 100 == 0) write_file_atomically(o.out / "load.csv", st.load_csv);
        st.next_row += o.load_interval;
        if (!failure.empty()) break;
      }
      for (; st.next_snapshot < snapshots.size() && u >= snapshots[st.next_snapshot] - 1e-12;
           ++st.next_snapshot)
        write_snapshot(o.out, snapshots[st.next_snapshot], sim.grains, st.reference, st.strain_ref);
      if (checkpoint_measure() >= next_checkpoint - 1e-12 * o.checkpoint_every) {
        write_checkpoint(checkpoint, sim, st, o);
        next_checkpoint += o.checkpoint_every;
      }
      const double fraction = o.steps > 0 ? double(sim.step_count()) / double(o.steps) : u / o.until;
      progress.update(std::min(1.0, fraction), sim.step_count());
      if ((signal = stop.requested()) != 0) break;
    }
    progress.finish();
    // The state as the loop left it is what a restart continues from; the steps since the last
    // full interval close load.csv as a last, partial row, kept out of the checkpoint.
    closing = st;
    if (failure.empty()) {
      write_checkpoint(checkpoint, sim, st, o);
      if (st.load_count > 0) failure = add_load_row(sim, probe, o, probe.displacement(), closing);
    }
    write_file_atomically(o.out / "load.csv", closing.load_csv);
  } catch (const std::exception& ex) {
    progress.finish();
    result.exit_code = 4;
    result.message = ex.what();
    return result;
  }
  result.peak_load = closing.peak_load;
  result.peak_displacement = closing.peak_displacement;
  result.steps = sim.step_count();
  result.steps_run = sim.step_count() - first_step;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  std::string status = failure.empty() ? "ok" : failure;
  if (signal != 0) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "interrupted by %s at step %lld (displacement %.6g m); continue with --restart %s",
                  signal_name(signal), static_cast<long long>(sim.step_count()),
                  probe.displacement(), checkpoint.c_str());
    status = b;
  }
  try {
    write_file_atomically(o.out / "run.json", run_json(sim, o, st, result, scene_name, status));
  } catch (const std::exception& ex) {
    result.exit_code = 4;
    result.message = ex.what();
    return result;
  }
  if (!failure.empty() || signal != 0) {
    result.exit_code = signal != 0 ? 128 + signal : 3;
    result.message = status;
    return result;
  }
  if (o.pictures) run_plot_script("plot_scene.py", {o.out.string(), "--kind", o.plot_kind}, scene_name);
  return result;
}

}  // namespace rolldem
