#include "pair_lab.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace rolldem {

const char* const kPairCsvHeader =
    "t,x_a,y_a,theta_a,vx_a,vy_a,omega_a,x_b,y_b,theta_b,vx_b,vy_b,omega_b,u_n,f_n,f_t,f_s,f_r,"
    "m_r,kinetic,stored,dissipated";

std::string pair_csv_line(const PairLabRow& r) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer,
                "%.9g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,"
                "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g",
                r.t, r.x_a, r.y_a, r.theta_a, r.vx_a, r.vy_a, r.omega_a, r.x_b, r.y_b, r.theta_b,
                r.vx_b, r.vy_b, r.omega_b, r.u_n, r.f_n, r.f_t, r.f_s, r.f_r, r.m_r, r.kinetic,
                r.stored, r.dissipated);
  return buffer;
}

namespace {
// Half-length of the segment standing for the infinite wall line, in metres beyond A.
constexpr double kWallHalfLength = 100.0;
}  // namespace

PairLab::PairLab(const PairLabConfig& config)
    : config_(config), sim_(0.1 * std::min(config.r_a, config.wall ? config.r_a : config.r_b)) {
  const PairLabConfig& c = config_;
  sim_.grain_contact = c.contact;
  sim_.wall_contact = c.contact;
  Grains& g = sim_.grains;
  const std::size_t a = g.add(c.position_a, c.r_a, mass_properties(c.mass_model, c.rho, c.r_a, c.thickness));
  g.vx[a] = c.velocity_a.x;
  g.vy[a] = c.velocity_a.y;
  g.omega[a] = c.omega_a;
  g.set_external_load(a, c.force_a, c.moment_a);
  PairKey key{0, 1};
  if (c.wall) {
    Wall w;
    w.p0 = {c.position_a.x - kWallHalfLength, c.position_b.y};
    w.p1 = {c.position_a.x + kWallHalfLength, c.position_b.y};
    w.pivot = {c.position_a.x, c.position_b.y};
    sim_.walls.push_back(w);
    key = {0, PairKey::wall_bit};
  } else {
    const std::size_t b =
        g.add(c.position_b, c.r_b, mass_properties(c.mass_model, c.rho, c.r_b, c.thickness));
    g.vx[b] = c.velocity_b.x;
    g.vy[b] = c.velocity_b.y;
    g.omega[b] = c.omega_b;
    if (c.fixed_b) g.held[b] = hold_all;
  }
  sim_.body_force.direction = {0.0, -1.0};
  sim_.body_force.magnitude = norm(c.gravity);
  if (sim_.body_force.magnitude > 0.0)
    sim_.body_force.direction = (1.0 / sim_.body_force.magnitude) * c.gravity;
  stability_ = sim_.stability({key});
  sim_.dt = c.dt > 0.0 ? c.dt : default_dt();
  sim_.integrator = c.integrator;
}

double PairLab::default_dt() const {
  // Stable with a factor 2 of margin, and at least 50 steps per contact half-period of the
  // stiffest mode (pi / omega_max), so a two-body run is accurate as well as stable.
  const double omega_max = std::sqrt(stability_.lambda_stiffness);
  double dt = 0.5 * stability_.dt_critical;
  if (omega_max > 0.0) dt = std::min(dt, std::numbers::pi / omega_max / 50.0);
  return dt;
}

PairLabRow PairLab::row_now(const ContactLoads& l, const Grains& before) const {
  // `before` holds x^n and v^{n-1/2}; the simulation now holds v^{n+1/2} (Euler: before holds
  // v^{n-1}, the simulation v^n).
  const Grains& g = sim_.grains;
  PairLabRow r;
  r.t = sim_.time() - sim_.dt;
  const bool euler = sim_.integrator == Integrator::euler;
  auto mean = [euler](double u, double v) { return euler ? v : 0.5 * (u + v); };
  r.x_a = before.x[0];
  r.y_a = before.y[0];
  r.theta_a = before.theta[0];
  r.vx_a = mean(before.vx[0], g.vx[0]);
  r.vy_a = mean(before.vy[0], g.vy[0]);
  r.omega_a = mean(before.omega[0], g.omega[0]);
  if (config_.wall) {
    r.x_b = config_.position_b.x;
    r.y_b = config_.position_b.y;
    r.u_n = before.r[0] - (before.y[0] - config_.position_b.y);
  } else {
    r.x_b = before.x[1];
    r.y_b = before.y[1];
    r.theta_b = before.theta[1];
    r.vx_b = mean(before.vx[1], g.vx[1]);
    r.vy_b = mean(before.vy[1], g.vy[1]);
    r.omega_b = mean(before.omega[1], g.omega[1]);
    r.u_n = before.r[0] + before.r[1] - std::hypot(before.x[0] - before.x[1], before.y[0] - before.y[1]);
  }
  r.f_n = l.f_n;
  r.f_t = l.f_t;
  r.f_s = l.f_s;
  r.f_r = l.f_r;
  r.m_r = l.m_r;
  const EnergyLedger e = sim_.energy();
  r.kinetic = e.kinetic;
  r.stored = e.stored;
  r.dissipated = e.dissipated;
  r.external_work = e.external_work;
  r.boundary_work = e.boundary_work;
  r.rolling_force_work = e.rolling_force_work;
  r.balance = e.balance();
  return r;
}

void PairLab::run(const std::function<void(const PairLabRow&)>& on_row) {
  const auto steps = static_cast<std::int64_t>(std::llround(config_.t_end / sim_.dt));
  std::vector<ContactLoads> record;
  Grains before;
  const int every = std::max(1, config_.every);
  for (std::int64_t n = 0; n <= steps; ++n) {
    const bool output = n % every == 0 || n == steps;
    if (output) before = sim_.grains;
    sim_.step(output ? &record : nullptr);
    if (output) on_row(row_now(record.empty() ? ContactLoads{} : record.front(), before));
  }
}

std::vector<PairLabRow> PairLab::run_all() {
  std::vector<PairLabRow> rows;
  run([&](const PairLabRow& r) { rows.push_back(r); });
  return rows;
}

}  // namespace rolldem
