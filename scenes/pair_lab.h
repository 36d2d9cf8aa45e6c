// The two-body laboratory: grain A against grain B or against the wall y = y_b (normal +y),
// run through the full engine (broad phase, store, force pass, integrator), one CSV row per
// `every` steps. Used by rolldem-pair and by the closed-form tests.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "simulation.h"

namespace rolldem {

struct PairLabConfig {
  bool wall = false;           // body B is the fixed line y = y_b instead of a grain
  double r_a = 0.005, r_b = 0.005;  // radii, m
  double rho = 2000.0;         // density, kg/m^3
  MassModel mass_model = MassModel::sphere;
  double thickness = 1.0;      // disk mass model only, m
  Vec2 position_a, position_b; // centres (B: y is the wall's y_b), m
  Vec2 velocity_a, velocity_b; // m/s
  double omega_a = 0.0, omega_b = 0.0;  // rad/s
  bool fixed_b = false;        // B keeps its initial velocity (held in all degrees of freedom)
  Vec2 gravity;                // m/s^2
  Vec2 force_a;                // applied to A, N
  double moment_a = 0.0;       // applied to A, N m
  ContactParams contact;       // Table I by default
  double dt = 0.0;             // s; 0: from the stability estimate
  Integrator integrator = Integrator::leapfrog;
  double t_end = 0.0;          // s
  int every = 1;               // steps between rows
};

// One row of output: everything at time t = n dt (positions x^n, velocities v^n: for leapfrog
// and velocity Verlet the mean of the half steps around n, for Euler the stored one; the loads
// the law gave at step n).
struct PairLabRow {
  double t = 0.0;
  double x_a = 0, y_a = 0, theta_a = 0, vx_a = 0, vy_a = 0, omega_a = 0;
  double x_b = 0, y_b = 0, theta_b = 0, vx_b = 0, vy_b = 0, omega_b = 0;
  double u_n = 0, f_n = 0, f_t = 0, f_s = 0, f_r = 0, m_r = 0;
  double kinetic = 0, stored = 0, dissipated = 0;
  // For the energy balance (not in the CSV): EnergyLedger's other terms and its balance().
  double external_work = 0, boundary_work = 0, rolling_force_work = 0, balance = 0;
};

// Column names of the CSV, exactly as the contract says.
extern const char* const kPairCsvHeader;
std::string pair_csv_line(const PairLabRow& row);

class PairLab {
 public:
  explicit PairLab(const PairLabConfig& config);

  // The stability estimate with A and B taken as touching, and the dt a run would use.
  const StabilityEstimate& stability() const { return stability_; }
  double default_dt() const;
  double dt() const { return sim_.dt; }

  // Runs to t_end, calling `on_row` every `every` steps (and at t = 0).
  void run(const std::function<void(const PairLabRow&)>& on_row);
  // Convenience: all rows.
  std::vector<PairLabRow> run_all();

  Simulation& simulation() { return sim_; }

 private:
  PairLabRow row_now(const ContactLoads& loads, const Grains& before) const;

  PairLabConfig config_;
  Simulation sim_;
  StabilityEstimate stability_;
};

}  // namespace rolldem
