#include "scene_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "atomic_file.h"
#include "nominal_strain.h"
#include "plot_script.h"
#include "progress.h"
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
std::vector<PairKey> touching_pairs(const Simulation& sim, double tolerance) {
  std::vector<PairKey> out;
  const Grains& g = sim.grains;
  for (const PairKey& key : sim.contacts().keys) {
    if (key.is_wall()) continue;
    const double d = std::hypot(g.x[key.a] - g.x[key.b], g.y[key.a] - g.y[key.b]);
    if (d <= (g.r[key.a] + g.r[key.b]) * (1.0 + tolerance)) out.push_back(key);
  }
  return out;
}

struct Timestep {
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
  if (budget <= 0.0 || other <= budget) return sim.grain_contact.c_theta;
  return sim.grain_contact.c_theta * budget / other;
}

Timestep choose_dt(Simulation& sim, const SceneRunOptions& o) {
  Timestep t;
  // Pairs within 1% of touching count as contacts: a random packing starts with micron gaps.
  const std::vector<PairKey> touching = touching_pairs(sim, kNearContact);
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
  if (t.dt > t.estimate.dt_critical && o.moment_dashpot == "clamp" && sim.grain_contact.c_theta > 0.0) {
    t.c_theta_used = stable_c_theta(sim, t.dt, t.estimate);
    sim.grain_contact.c_theta = sim.wall_contact.c_theta = t.c_theta_used;
    t.estimate = sim.stability(touching);
    if (t.c_theta_used < t.c_theta_given) {
      char b[300];
      std::snprintf(b, sizeof b,
                    "c_theta %.4g N m s/rad is beyond its explicit limit at dt %.4g s; clamped to "
                    "%.4g (--moment-dashpot paper keeps it)",
                    t.c_theta_given, t.dt, t.c_theta_used);
      t.warning = b;
    }
  }
  if (t.dt > t.estimate.dt_critical) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "dt %.4g s exceeds the linear stability limit %.4g s (limited by %s): "
                  "dashpots inside a Coulomb cap saturate at it and alternate sign (bounded); "
                  "springs and normal dashpot are stable below %.4g s",
                  t.dt, t.estimate.dt_critical, t.estimate.limited_by.c_str(),
                  t.estimate.dt_uncapped);
    t.warning += (t.warning.empty() ? "" : "; ") + std::string(b);
  }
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

void write_snapshot(const std::filesystem::path& dir, double displacement, const Grains& g,
                    const Grains& reference, const StrainReference& strain_ref) {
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

}  // namespace

SceneRunResult run_scene(Simulation& sim, const SceneProbe& probe, const SceneRunOptions& o,
                         const std::string& scene_name) {
  SceneRunResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  std::filesystem::create_directories(o.out);
  // A file that cannot be written ends the run with exit code 4.
  auto write_output = [&](const char* name, const std::string& text) {
    try {
      write_file_atomically(o.out / name, text);
      return true;
    } catch (const std::exception& ex) {
      result.exit_code = 4;
      result.message = ex.what();
      return false;
    }
  };
  if (!o.config_toml.empty() && !write_output("config.toml", o.config_toml)) return result;

  sim.update_pairs();
  const Timestep timestep = choose_dt(sim, o);
  sim.dt = result.dt = timestep.dt;
  if (!timestep.warning.empty()) std::fprintf(stderr, "%s: note: %s\n", scene_name.c_str(), timestep.warning.c_str());
  if (!std::isfinite(sim.dt)) {
    result.exit_code = 2;
    result.message = "no contact in the initial configuration to estimate a time step from (give --dt)";
    return result;
  }
  if (o.before_loading) {
    result.message = o.before_loading(sim);
    if (!result.message.empty()) {
      result.exit_code = 3;
      return result;
    }
  }
  const StrainReference strain_ref =
      strain_reference(sim.grains, touching_pairs(sim, kNearContact), kNearContact);
  const Grains reference = sim.grains;
  write_reference(o.out, reference);

  std::vector<double> snapshots = o.snapshots;
  std::sort(snapshots.begin(), snapshots.end());
  std::size_t next_snapshot = 0;
  std::ostringstream load_csv;
  load_csv << "displacement,load,load_bottom,kinetic,stored,dissipated,boundary_work,"
              "rolling_force_work,contacts,sliding_fraction,mean_abs_rotation";
  for (const auto& column : probe.columns) load_csv << ',' << column.first;
  load_csv << '\n';
  std::size_t rows = 0;
  auto flush_load = [&] { write_file_atomically(o.out / "load.csv", load_csv.str()); };

  double next_row = o.load_interval;
  double load_sum = 0.0;
  long long load_count = 0;
  ProgressMeter progress("steps", o.progress && ProgressMeter::stderr_is_terminal());
  // A grain thrown out of the assembly is physics (an elastic panel that buckles releases its
  // energy as flying grains); a grain farther from its start than the energy put in could have
  // carried it is a blow-up. With all the energy E in the grain of mass m, its speed stays
  // below sqrt(2 E / m), so by time t it is within L + t sqrt(2 E_max / m) of where it started
  // (L: the assembly's size, a margin for the initial arrangement).
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (std::size_t i = 0; i < sim.grains.size(); ++i) {
    x_lo = std::min(x_lo, sim.grains.x[i]);
    x_hi = std::max(x_hi, sim.grains.x[i]);
    y_lo = std::min(y_lo, sim.grains.y[i]);
    y_hi = std::max(y_hi, sim.grains.y[i]);
  }
  const double assembly_size = std::max(x_hi - x_lo, y_hi - y_lo);
  const double start_time = sim.time();
  double energy_max = 0.0;  // largest energy put in so far, J
  auto beyond_energy_reach = [&]() -> long {
    const double t = sim.time() - start_time;
    for (std::size_t i = 0; i < sim.grains.size(); ++i) {
      const double reach = assembly_size + t * std::sqrt(2.0 * energy_max / sim.grains.m[i]);
      const double dx = sim.grains.x[i] - reference.x[i], dy = sim.grains.y[i] - reference.y[i];
      if (!(dx * dx + dy * dy <= reach * reach)) return static_cast<long>(i);
    }
    return -1;
  };
  const EnergyLedger e0 = sim.energy();
  const double e0_total = e0.kinetic + e0.stored;
  auto done = [&] {
    return o.steps > 0 ? sim.step_count() >= o.steps : probe.displacement() >= o.until - 1e-15;
  };
  std::string failure;
  try {
    while (!done()) {
      sim.step();
      load_sum += probe.load();
      ++load_count;
      const double u = probe.displacement();
      if (u >= next_row - 1e-15 || done()) {
        const EnergyLedger e = sim.energy();
        const double load = load_sum / static_cast<double>(load_count);
        load_sum = 0.0;
        load_count = 0;
        double abs_rotation = 0.0;
        for (double th : sim.grains.theta) abs_rotation += std::abs(th);
        abs_rotation /= static_cast<double>(sim.grains.size());
        const StepStats& s = sim.last_step();
        char line[512];
        std::snprintf(line, sizeof line, "%.8g,%.8g,%.8g,%.6g,%.6g,%.6g,%.6g,%.6g,%zu,%.5f,%.6g",
                      u, load, s.plate_load_bottom, e.kinetic, e.stored, e.dissipated,
                      e.boundary_work, e.rolling_force_work, s.active_contacts,
                      s.active_contacts ? double(s.sliding_contacts) / s.active_contacts : 0.0,
                      abs_rotation);
        load_csv << line;
        for (const auto& column : probe.columns) {
          std::snprintf(line, sizeof line, ",%.8g", column.second());
          load_csv << line;
        }
        load_csv << '\n';
        if (load > result.peak_load) {
          result.peak_load = load;
          result.peak_displacement = u;
        }
        if (++rows % 100 == 0) flush_load();
        next_row += o.load_interval;
        // Instability: non-finite state, kinetic energy beyond all the work put in, or (where
        // the scene asks) an energy balance off by more than balance_limit of it.
        const double input = std::abs(e.boundary_work) + std::abs(e.external_work) +
                             std::abs(e.rolling_force_work) + e0_total;
        energy_max = std::max(energy_max, input);
        const long gone = beyond_energy_reach();
        const bool unbalanced =
            o.balance_limit > 0.0 && std::abs(e.balance() - e0.balance()) > o.balance_limit * input;
        if (!std::isfinite(e.kinetic) || !std::isfinite(load) || e.kinetic > 2.0 * input + 1e-9 ||
            gone >= 0 || unbalanced) {
          const std::string what = !std::isfinite(e.kinetic) || !std::isfinite(load)
                                       ? "non-finite state"
                                   : gone >= 0 ? "grain " + std::to_string(gone) +
                                                     " is farther than the work put in can carry it"
                                   : unbalanced ? "the energy balance is off by more than " +
                                                      format("%g", o.balance_limit) + " times the work put in"
                                                : "kinetic energy exceeds the work put in";
          char b[400];
          std::snprintf(b, sizeof b,
                        "unstable at step %lld (displacement %.4g m): %s; dt %.4g s, the stability "
                        "estimate recommends dt <= %.4g s (springs and normal dashpots)",
                        static_cast<long long>(sim.step_count()), u, what.c_str(), sim.dt,
                        timestep.estimate.dt_uncapped);
          failure = b;
          break;
        }
      }
      while (next_snapshot < snapshots.size() && u >= snapshots[next_snapshot] - 1e-12) {
        write_snapshot(o.out, snapshots[next_snapshot], sim.grains, reference, strain_ref);
        ++next_snapshot;
      }
      const double fraction = o.steps > 0 ? double(sim.step_count()) / double(o.steps) : u / o.until;
      progress.update(std::min(1.0, fraction), sim.step_count());
    }
    progress.finish();
    flush_load();
  } catch (const std::exception& ex) {
    progress.finish();
    result.exit_code = 4;
    result.message = ex.what();
    return result;
  }
  result.steps = sim.step_count();
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  const StabilityEstimate& st = timestep.estimate;
  std::ostringstream json;
  json << "{\n  \"scene\": \"" << scene_name << "\",\n  \"rolldem_version\": \"0.1.0\",\n"
       << "  \"parameters\": " << o.parameters_json << ",\n"
       << "  \"dt\": " << sim.dt << ",\n  \"dt_rule\": \"" << timestep.rule << "\",\n"
       << "  \"threads\": " << sim.threads << ",\n"
       << "  \"stability\": {\"dt_critical\": " << json_number(st.dt_critical)
       << ", \"limited_by\": \"" << st.limited_by << "\", \"dt_springs_only\": "
       << json_number(st.dt_springs_only) << ", \"dt_uncapped\": " << json_number(st.dt_uncapped)
       << ", \"dt_dashpots_only\": " << json_number(st.dt_dashpots_only)
       << ", \"dt_paper_eq38\": " << json_number(st.dt_paper_eq38) << "},\n"
       << "  \"warning\": \"" << timestep.warning << "\",\n"
       << "  \"c_theta_given\": " << timestep.c_theta_given << ",\n  \"c_theta_used\": "
       << timestep.c_theta_used << ",\n"
       << "  \"grains\": " << sim.grains.size() << ",\n  \"steps\": " << result.steps << ",\n"
       << "  \"wall_seconds\": " << result.wall_seconds << ",\n"
       << "  \"particle_steps_per_second\": "
       << double(result.steps) * double(sim.grains.size()) / std::max(result.wall_seconds, 1e-9)
       << ",\n  \"peak_load\": " << result.peak_load << ",\n  \"peak_displacement\": "
       << result.peak_displacement << ",\n  \"status\": \"" << (failure.empty() ? "ok" : failure)
       << "\"\n}\n";
  if (!write_output("run.json", json.str())) return result;
  if (!failure.empty()) {
    result.exit_code = 3;
    result.message = failure;
    return result;
  }
  if (o.pictures) run_plot_script("plot_scene.py", {o.out.string(), "--kind", o.plot_kind}, scene_name);
  return result;
}

}  // namespace rolldem
