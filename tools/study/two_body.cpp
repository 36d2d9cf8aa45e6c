#include "two_body.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <utility>

#include "closed_forms.h"
#include "pair_lab.h"

namespace rolldem {

const char* const kTwoBodyCsvHeader =
    "case,engine,dt,dt_over_critical,dt_over_contact,gap_phase,measured,closed_form,rel_error,"
    "wall_seconds,note";

std::string two_body_csv_line(const TwoBodyRow& r) {
  char b[512];
  std::snprintf(b, sizeof b, "%s,%s,%.9g,%.9g,%.9g,%.4g,%.12g,%.12g,%.6g,%.6g,%s",
                r.case_name.c_str(), r.engine.c_str(), r.dt, r.dt_over_critical, r.dt_over_contact,
                r.gap_phase, r.measured, r.closed_form, r.rel_error, r.wall_seconds, r.note.c_str());
  return b;
}

namespace {

using namespace two_body_case;

MassProperties grain_mass() { return mass_properties(MassModel::sphere, density, radius, 1.0); }

// Every mechanism off but the linear normal spring.
ContactParams bare_linear() {
  ContactParams p;
  p.normal_law = NormalLaw::linear;
  p.k_n = k_n;
  p.c_n = p.k_s = p.c_s = p.mu_s = p.k_r = p.c_r = p.mu_r = p.k_theta = p.c_theta = 0.0;
  p.rolling_eccentricity = 0.0;
  return p;
}

double impact_dashpot() { return 2.0 * zeta * std::sqrt(k_n * grain_mass().m); }  // N s/m
// The head-on impact's dashpot, N s/m.
double head_on_dashpot(TwoBodyFamily family) {
  return family == TwoBodyFamily::impact ? impact_dashpot() : 0.0;
}

// The case's configuration with dt left at 0 (set by the caller), and its closed-form values.
PairLabConfig case_config(TwoBodyFamily family) {
  const MassProperties A = grain_mass();
  PairLabConfig c;
  c.wall = true;
  c.r_a = radius;
  c.position_b = {0.0, 0.0};
  c.contact = bare_linear();
  switch (family) {
    case TwoBodyFamily::impact:
    case TwoBodyFamily::undamped_impact: {
      const ImpactClosedForm f = impact_closed_form(k_n, head_on_dashpot(family), A.m, impact_speed);
      c.contact.c_n = head_on_dashpot(family);
      // Two contact durations of free flight first, the same for every dt.
      const double gap = 2.0 * impact_speed * f.t_unclipped;
      c.position_a = {0.0, radius + gap};
      c.velocity_a = {0.0, -impact_speed};
      c.t_end = gap / impact_speed + 1.5 * f.t_unclipped;
      break;
    }
    case TwoBodyFamily::oblique: {
      const ImpactClosedForm f = impact_closed_form(k_n, impact_dashpot(), A.m, oblique_v_n);
      c.contact.c_n = impact_dashpot();
      c.contact.k_s = 2e6;
      c.contact.c_s = 2.0;
      c.contact.mu_s = mu_s;
      c.position_a = {0.0, radius};
      c.velocity_a = {oblique_v_t, -oblique_v_n};
      c.t_end = 1.2 * f.t_unclipped;
      break;
    }
    case TwoBodyFamily::sticking: {
      const ObliqueStickingClosedForm f =
          oblique_sticking_closed_form(k_n, oblique_v_n, sticking_v_t, mu_s, A.m, A.I, radius);
      c.contact.k_s = f.k_s;
      c.contact.mu_s = mu_s;
      c.position_a = {0.0, radius};
      c.velocity_a = {sticking_v_t, -oblique_v_n};
      c.t_end = 1.2 * std::numbers::pi * std::sqrt(A.m / k_n);
      break;
    }
    case TwoBodyFamily::rolling: {
      c.contact.c_n = 0.4;
      c.contact.k_s = 2e6;
      c.contact.c_s = 0.4;
      c.contact.mu_s = mu_s;
      c.contact.k_theta = 1.0;
      c.contact.rolling_eccentricity = eccentricity;
      c.gravity = {0.0, -gravity};
      c.position_a = {0.0, radius - A.m * gravity / k_n};  // at its static overlap
      c.velocity_a = {roll_speed, 0.0};
      c.omega_a = -roll_speed / radius;
      const RollToStopClosedForm f =
          roll_to_stop_closed_form(eccentricity, gravity, roll_speed, A.m, A.I, radius);
      c.t_end = 1.25 * f.t_stop;
      break;
    }
  }
  return c;
}

bool finite_row(const PairLabRow& r) {
  return std::isfinite(r.x_a) && std::isfinite(r.y_a) && std::isfinite(r.vx_a) &&
         std::isfinite(r.vy_a) && std::isfinite(r.omega_a);
}

}  // namespace

TwoBodyScales two_body_scales(TwoBodyFamily family) {
  const PairLab lab(case_config(family));
  return {lab.stability().dt_critical, std::numbers::pi * std::sqrt(grain_mass().m / k_n)};
}

bool has_gap_phase(TwoBodyFamily family) { return family != TwoBodyFamily::rolling; }

std::vector<TwoBodyRow> run_two_body(TwoBodyFamily family, Integrator integrator, double dt_fraction,
                                     double gap_phase) {
  const TwoBodyScales scales = two_body_scales(family);
  PairLabConfig config = case_config(family);
  config.dt = dt_fraction * scales.dt_critical;
  config.integrator = integrator;
  if (!has_gap_phase(family)) gap_phase = 0.0;
  // Farther by gap_phase steps of approach at the normal speed, and as much longer a run.
  config.position_a.y -= gap_phase * config.velocity_a.y * config.dt;
  config.t_end += gap_phase * config.dt;
  const MassProperties A = grain_mass();

  // What the rows give, gathered as they stream by (a rolling run has ~1e5 of them).
  bool unstable = false;
  double overlap_begin = NAN, overlap_end = NAN;  // s, u_n's sign changes, interpolated
  double stop_x = NAN;                            // m, where vx_a first reaches 0, interpolated
  PairLabRow previous, last;
  bool first = true;
  PairLab lab(config);
  const auto start = std::chrono::steady_clock::now();
  lab.run([&](const PairLabRow& r) {
    if (!finite_row(r)) unstable = true;
    if (!first && !unstable) {
      if (std::isnan(overlap_begin) && previous.u_n <= 0.0 && r.u_n > 0.0)
        overlap_begin = previous.t + (r.t - previous.t) * -previous.u_n / (r.u_n - previous.u_n);
      if (!std::isnan(overlap_begin) && std::isnan(overlap_end) && previous.u_n > 0.0 && r.u_n <= 0.0)
        overlap_end = previous.t + (r.t - previous.t) * previous.u_n / (previous.u_n - r.u_n);
      if (std::isnan(stop_x) && previous.vx_a > 0.0 && r.vx_a <= 0.0)
        stop_x = previous.x_a + (r.x_a - previous.x_a) * previous.vx_a / (previous.vx_a - r.vx_a);
    }
    previous = r;
    last = r;
    first = false;
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  TwoBodyRow base;
  base.engine = integrator_name(integrator);
  base.dt = lab.dt();
  base.dt_over_critical = lab.dt() / scales.dt_critical;
  base.dt_over_contact = lab.dt() / scales.contact_duration;
  base.gap_phase = gap_phase;
  base.wall_seconds = wall;
  auto row = [&](const char* name, double measured, double want, const char* missing) {
    TwoBodyRow out = base;
    out.case_name = name;
    out.closed_form = want;
    out.measured = unstable ? NAN : measured;
    if (unstable)
      out.note = "unstable (non-finite state)";
    else if (std::isnan(measured))
      out.note = missing;
    out.rel_error = relative_error(out.measured, want);
    return out;
  };
  switch (family) {
    case TwoBodyFamily::impact:
    case TwoBodyFamily::undamped_impact: {
      const ImpactClosedForm f = impact_closed_form(k_n, head_on_dashpot(family), A.m, impact_speed);
      const bool separated = !std::isnan(overlap_end);
      const bool damped = family == TwoBodyFamily::impact;
      return {row(damped ? "restitution" : "restitution-undamped",
                  separated ? last.vy_a / impact_speed : NAN, f.restitution, "no separation before t_end"),
              row(damped ? "contact-time" : "contact-time-undamped", overlap_end - overlap_begin,
                  f.t_overlap, "no separation before t_end")};
    }
    case TwoBodyFamily::oblique: {
      const ImpactClosedForm f = impact_closed_form(k_n, impact_dashpot(), A.m, oblique_v_n);
      const ObliqueSlidingClosedForm o =
          oblique_sliding_closed_form(f.restitution, oblique_v_n, oblique_v_t, mu_s, A.m, A.I, radius);
      return {row("oblique-spin", last.u_n <= 0.0 ? last.omega_a : NAN, o.omega_after,
                  "no separation before t_end")};
    }
    case TwoBodyFamily::sticking: {
      const ObliqueStickingClosedForm f =
          oblique_sticking_closed_form(k_n, oblique_v_n, sticking_v_t, mu_s, A.m, A.I, radius);
      return {row("oblique-spin-sticking", last.u_n <= 0.0 ? last.omega_a : NAN, f.omega_after,
                  "no separation before t_end")};
    }
    case TwoBodyFamily::rolling: {
      const RollToStopClosedForm f =
          roll_to_stop_closed_form(eccentricity, gravity, roll_speed, A.m, A.I, radius);
      return {row("roll-stop-distance", stop_x, f.d_stop, "no stop before 1.25 t_stop")};
    }
  }
  return {};
}

std::vector<ConvergenceOrder> convergence_orders(const std::vector<TwoBodyRow>& rows, double floor) {
  // Per case and engine (in the order first seen): dt -> the largest usable error over phases.
  std::map<std::pair<std::string, std::string>, std::map<double, double>> envelopes;
  std::vector<std::pair<std::string, std::string>> order_seen;
  for (const TwoBodyRow& r : rows) {
    auto key = std::make_pair(r.case_name, r.engine);
    if (!envelopes.count(key)) order_seen.push_back(key);
    std::map<double, double>& envelope = envelopes[key];
    if (!r.note.empty() || !std::isfinite(r.rel_error) || r.rel_error <= floor) continue;
    envelope[r.dt] = std::max(envelope.count(r.dt) ? envelope[r.dt] : 0.0, r.rel_error);
  }
  std::vector<ConvergenceOrder> out;
  for (const auto& key : order_seen) {
    ConvergenceOrder c{key.first, key.second, NAN, 0, NAN};
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [dt, error] : envelopes[key]) {
      const double x = std::log(dt), y = std::log(error);
      n += 1;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      c.error_at_largest_dt = error;  // the map is in ascending dt
    }
    c.points = static_cast<int>(n);
    if (n >= 2 && n * sxx - sx * sx > 0.0) c.order = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    out.push_back(c);
  }
  return out;
}

}  // namespace rolldem
