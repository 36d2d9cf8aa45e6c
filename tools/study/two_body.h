// rolldem-study two-body: the closed-form two-body cases (tools/study/closed_forms.h) run
// through the full engine (scenes/pair_lab.h) for each integrator over a range of dt, and
// through Box2D's own solver (tools/study/two_body_box2d.h). One TwoBodyRow per measured value.
//
// The cases, all a grain (r = 5 mm, rho = 2000 kg/m^3, sphere mass model) against the wall
// y = 0, with the linear normal law of Table II (k_n = 5e6 N/m) and every other mechanism off
// unless named:
//   impact:  head-on at v0 = 0.4 m/s, damping ratio zeta = 0.1 (c_n = 2 zeta sqrt(k_n m)),
//            clipped: gives the rows `restitution` and `contact-time` (the overlap's duration).
//   undamped impact: the same with c_n = 0 (e = 1, contact time pi sqrt(m/k_n)): the rows
//            `restitution-undamped` and `contact-time-undamped`, the integrator's order without
//            the dashpot.
//   oblique: v_n = 0.2, v_t = 1.5 m/s, mu_s = 0.5, k_s = 2e6 N/m, c_s = 2 N s/m: sliding
//            throughout; row `oblique-spin` (the spin after the impact).
//   sticking: v_n = v_t = 0.2 m/s, no damping, k_s tuned to k_n I/(I + m r^2), mu_s = 0.5: the
//            contact sticks throughout and the slip reverses; row `oblique-spin-sticking`.
//   rolling: rolling at v0 = 0.01 m/s on the wall under g = 9.81 m/s^2, rolling moment capped at
//            e F_N, e = 2e-4 m (k_theta = 1 N m/rad, k_s = 2e6 N/m, mu_s = 0.5, c_n = c_s =
//            0.4): row `roll-stop-distance`.
#pragma once

#include <string>
#include <vector>

#include "integrator.h"
#include "relative_error.h"

namespace rolldem {

// The cases' parameters, shared by the rolldem and the Box2D runs.
namespace two_body_case {
inline constexpr double radius = 0.005;        // m
inline constexpr double density = 2000.0;      // kg/m^3
inline constexpr double k_n = 5e6;             // N/m, Table II
inline constexpr double gravity = 9.81;        // m/s^2
inline constexpr double impact_speed = 0.4;    // m/s
inline constexpr double zeta = 0.1;            // damping ratio of the damped impact
inline constexpr double oblique_v_n = 0.2;     // m/s
inline constexpr double oblique_v_t = 1.5;     // m/s
inline constexpr double sticking_v_t = 0.2;    // m/s (v_n as oblique_v_n)
inline constexpr double mu_s = 0.5;            // sliding friction of the oblique and rolling cases
inline constexpr double roll_speed = 0.01;     // m/s
inline constexpr double eccentricity = 2e-4;   // rolling eccentricity e, m
}  // namespace two_body_case

enum class TwoBodyFamily { impact, undamped_impact, oblique, sticking, rolling };
inline constexpr TwoBodyFamily kTwoBodyFamilies[] = {
    TwoBodyFamily::impact, TwoBodyFamily::undamped_impact, TwoBodyFamily::oblique,
    TwoBodyFamily::sticking, TwoBodyFamily::rolling};

struct TwoBodyRow {
  // restitution | contact-time | restitution-undamped | contact-time-undamped | oblique-spin |
  // oblique-spin-sticking | roll-stop-distance
  std::string case_name;
  std::string engine;             // an integrator's name, or box2d... (two_body_box2d.h)
  double dt = 0.0;                // s
  double dt_over_critical = 0.0;  // dt / rolldem's stability estimate for the case (leapfrog's)
  double dt_over_contact = 0.0;   // dt / the normal contact duration pi sqrt(m / k_n)
  // Where in a step the contact begins: the impacts start gap_phase x (one step's approach)
  // farther away (0 to 1; 0 for the rolling case).
  double gap_phase = 0.0;
  double measured = 0.0, closed_form = 0.0;  // the case's unit (1, s, rad/s, m)
  double rel_error = 0.0;         // |measured - closed_form| / |closed_form|
  double wall_seconds = 0.0;      // of the run the value comes from
  std::string note;               // empty, or what went wrong / what the engine lacks
};


extern const char* const kTwoBodyCsvHeader;
std::string two_body_csv_line(const TwoBodyRow& row);

// The estimated stable limit (s) and normal contact duration (s) of a family's case.
struct TwoBodyScales {
  double dt_critical = 0.0, contact_duration = 0.0;
};
TwoBodyScales two_body_scales(TwoBodyFamily family);

// Runs a family's case with `integrator` at dt = dt_fraction x its dt_critical; the impacts give
// two rows each, the others one. A run that goes unstable (non-finite state) or never gives its
// measure (no separation, no stop) has measured = NaN and a note. `gap_phase` (0 to 1, all but
// the rolling case) moves the start away by that fraction of a step's approach, so
// that the contact begins elsewhere inside a step.
std::vector<TwoBodyRow> run_two_body(TwoBodyFamily family, Integrator integrator,
                                     double dt_fraction, double gap_phase = 0.0);
// Whether gap_phase changes a family's run.
bool has_gap_phase(TwoBodyFamily family);

// Observed order of convergence: the least-squares slope of log(rel_error) against log(dt)
// over the rows of one case and engine with a finite error above `floor` (rounding) and no note,
// taking at each dt the largest error over the gap phases (the error's envelope: a single
// phase's error changes sign with where the contact falls inside a step).
struct ConvergenceOrder {
  std::string case_name, engine;
  double order = 0.0;  // NaN when fewer than 2 points
  int points = 0;
  double error_at_largest_dt = 0.0;  // the envelope's rel_error at the largest dt used
};
std::vector<ConvergenceOrder> convergence_orders(const std::vector<TwoBodyRow>& rows,
                                                 double floor = 1e-10);

}  // namespace rolldem
