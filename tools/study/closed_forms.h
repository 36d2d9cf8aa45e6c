// Two-body closed forms (derivations: docs/closed-forms.md), shared by the closed-form tests
// (tests/pair_closed_form_test.cpp) and rolldem-study two-body. Pure functions of the physical
// parameters; nothing here runs the engine.
#pragma once

namespace rolldem {

// The 1-DOF impact m u'' = -max(0, k u + c u'), u(0) = 0, u'(0) = v0 (docs s.1): a linear
// normal spring k (N/m) and dashpot c (N s/m) on the effective mass m_eff (kg), approach speed
// v0 (m/s), the force clipped at zero (no attraction while separating).
struct ImpactClosedForm {
  double omega = 0, gamma = 0, omega_d = 0;  // sqrt(k/m), c/(2m), sqrt(omega^2 - gamma^2), 1/s
  double t_force = 0;      // t*: the force reaches zero (clipping starts), s
  double t_overlap = 0;    // the overlap returns to zero: t* + c/k, s
  double restitution = 0;  // clipped-dashpot restitution coefficient
  double f_peak = 0;       // N
  double t_unclipped = 0;  // pi/omega_d: the overlap duration if the dashpot could pull, s
  double e_unclipped = 0;  // exp(-gamma pi/omega_d)
};
ImpactClosedForm impact_closed_form(double k, double c, double m_eff, double v0);

// A grain (mass m kg, inertia I kg m^2, radius r m) hits a fixed wall at normal speed v_n and
// tangential speed v_t (m/s), not spinning, with the Coulomb cap mu F_N binding throughout
// (docs s.2.1): the tangential impulse is -mu (1 + e) m v_n, e the normal restitution.
struct ObliqueSlidingClosedForm {
  double v_t_after = 0;     // m/s
  double omega_after = 0;   // rad/s (counter-clockwise; the slip along +x spins it clockwise)
  // Sliding lasts the whole contact iff the slip v_t + r omega stays positive to the end:
  // v_t > mu (1 + e) v_n (1 + m r^2 / I).
  bool slides_throughout = false;
};
ObliqueSlidingClosedForm oblique_sliding_closed_form(double restitution, double v_n, double v_t,
                                                     double mu, double m, double I, double r);

// The same impact without damping, with a linear normal spring k_n (N/m) and the tangential
// spring tuned to k_s = k_n I/(I + m r^2) (docs s.2.2): the slip oscillator (mass
// m_t = m I/(I + m r^2)) then has the normal frequency, so F_T/F_N = -(m_t/m)(v_t/v_n) all
// through the contact, which sticks iff that is below mu; the slip velocity reverses.
struct ObliqueStickingClosedForm {
  double k_s = 0;            // the tuned tangential stiffness, N/m
  double force_ratio = 0;    // F_T / F_N
  double v_t_after = 0;      // v_t (1 - 2 m_t/m), m/s
  double omega_after = 0;    // -2 v_t m_t r / I, rad/s
  bool sticks_throughout = false;  // |F_T/F_N| < mu
};
ObliqueStickingClosedForm oblique_sticking_closed_form(double k_n, double v_n, double v_t,
                                                       double mu, double m, double I, double r);

// A grain rolling without slip on a wall under gravity g (m/s^2), from speed v0 (m/s), braked by
// the rolling moment at its cap e F_N = e m g (e the rolling eccentricity, m) (docs s.4):
// (I + m r^2) v' = -e m g r, so a constant deceleration until it stops.
struct RollToStopClosedForm {
  double deceleration = 0;  // e m g r / (I + m r^2), m/s^2
  double t_stop = 0;        // v0 / deceleration, s
  double d_stop = 0;        // v0^2 / (2 deceleration), m
};
RollToStopClosedForm roll_to_stop_closed_form(double e, double g, double v0, double m, double I,
                                              double r);

}  // namespace rolldem
