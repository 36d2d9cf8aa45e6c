#include "closed_forms.h"

#include <cmath>
#include <numbers>

namespace rolldem {

ImpactClosedForm impact_closed_form(double k, double c, double m_eff, double v0) {
  ImpactClosedForm f;
  f.omega = std::sqrt(k / m_eff);
  f.gamma = c / (2.0 * m_eff);
  f.omega_d = std::sqrt(f.omega * f.omega - f.gamma * f.gamma);
  const double w2 = f.omega * f.omega, g = f.gamma, wd = f.omega_d;
  // F(t) = m_eff (v0/wd) e^{-g t} [a sin(wd t) + b cos(wd t)]
  const double a = w2 - 2.0 * g * g, b = 2.0 * g * wd;
  const double phi_star = std::numbers::pi - std::atan2(b, a);
  f.t_force = phi_star / wd;
  f.t_overlap = f.t_force + c / k;
  f.restitution = std::exp(-g * f.t_force) * (g / wd * std::sin(phi_star) - std::cos(phi_star));
  const double phi_peak = std::atan2(wd * (w2 - 4.0 * g * g), g * (3.0 * w2 - 4.0 * g * g));
  if (phi_peak > 0.0) {
    f.f_peak = m_eff * v0 / wd * std::exp(-g * phi_peak / wd) *
               (a * std::sin(phi_peak) + b * std::cos(phi_peak));
  } else {
    f.f_peak = c * v0;  // over-damped enough that the force is largest at first touch
  }
  f.t_unclipped = std::numbers::pi / wd;
  f.e_unclipped = std::exp(-g * std::numbers::pi / wd);
  return f;
}

ObliqueSlidingClosedForm oblique_sliding_closed_form(double restitution, double v_n, double v_t,
                                                     double mu, double m, double I, double r) {
  ObliqueSlidingClosedForm f;
  const double impulse = (1.0 + restitution) * v_n;  // J_n / m, m/s
  f.v_t_after = v_t - mu * impulse;
  f.omega_after = -mu * impulse * m * r / I;
  f.slides_throughout = v_t - mu * impulse * (1.0 + m * r * r / I) > 0.0;
  return f;
}

ObliqueStickingClosedForm oblique_sticking_closed_form(double k_n, double v_n, double v_t,
                                                       double mu, double m, double I, double r) {
  ObliqueStickingClosedForm f;
  const double m_t = m * I / (I + m * r * r);  // kg
  f.k_s = k_n * m_t / m;
  f.force_ratio = -(m_t / m) * (v_t / v_n);
  f.v_t_after = v_t * (1.0 - 2.0 * m_t / m);
  f.omega_after = -2.0 * v_t * m_t * r / I;
  f.sticks_throughout = std::abs(f.force_ratio) < mu;
  return f;
}

RollToStopClosedForm roll_to_stop_closed_form(double e, double g, double v0, double m, double I,
                                              double r) {
  RollToStopClosedForm f;
  f.deceleration = e * m * g * r / (I + m * r * r);
  f.t_stop = v0 / f.deceleration;
  f.d_stop = v0 * v0 / (2.0 * f.deceleration);
  return f;
}

}  // namespace rolldem
