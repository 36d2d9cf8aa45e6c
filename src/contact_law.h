// The contact law of Li, Chu & Feng (2005), eqs. 20-35, as pure functions:
// (increments, history, parameters) -> (loads, new history). No world, no globals.
//
// Fixed call order (MODEL.md section 3): normal -> sliding -> rolling force -> total cap
// -> rolling moment. Sign convention: forces and the moment act on grain A, in A's local
// frame (n from B to A, tangent x = (n_y, -n_x)); an increment du > 0 stretches a spring
// whose force then pushes back (f <- f - k du).
#pragma once

#include <cstdint>

namespace rolldem {

enum class NormalLaw : std::uint8_t {
  linear,       // k_N = k_n                     (slopes, section 6.2)
  exponential,  // k_N = k_n exp(u_N/(r_A+r_B))  (panel, eq. 35)
};

enum class RollingForceMode : std::uint8_t {
  paper,   // eq. 36 per grain: F_r acts on A and B in the same global direction (MODEL.md s.4)
  torque,  // F_r acts only through equal and opposite torques +-r_eff F_r: momentum conserved
};

// Every coefficient of one contact type. Defaults: the paper's Table I (panel).
struct ContactParams {
  NormalLaw normal_law = NormalLaw::exponential;
  double k_n = 2.5e8;                  // normal stiffness k_N0, N/m
  double c_n = 0.4;                    // normal dashpot, N s/m
  double k_s = 1.0e8;                  // sliding spring, N/m
  double c_s = 0.4;                    // sliding dashpot, N s/m
  double mu_s = 0.5;                   // sliding friction coefficient, -
  double k_r = 1.0e6;                  // rolling-force spring, N/m
  double c_r = 0.4;                    // rolling-force dashpot, N s/m
  double mu_r = 0.05;                  // rolling friction force coefficient, -
  double k_theta = 2.5;                // rolling-moment spring, N m/rad
  double c_theta = 0.4;                // rolling-moment dashpot, N m s/rad
  double rolling_eccentricity = 1e-4;  // e = r mu_theta: moment cap |M_r| <= e F_N, m
  RollingForceMode rolling_force = RollingForceMode::paper;
};

// What the law remembers between steps for one contact (MODEL.md section 3).
struct ContactHistory {
  double f_s = 0.0;      // sliding spring force, N
  double f_r = 0.0;      // rolling-force spring, N
  double m_s = 0.0;      // rolling-moment spring, N m
  double u_n_prev = 0.0; // overlap at the previous step (negative: gap), m
};

// Relative motion of A with respect to B over one step (MODEL.md section 2, eqs. 14-19, 33).
struct ContactIncrements {
  double u_n = 0.0;        // overlap r_A + r_B - d at the end of the step, m
  double du_s = 0.0;       // sliding displacement increment da + db, m           (eq. 15)
  double du_r = 0.0;       // rolling tangential displacement increment da - db, m (eq. 19)
  double dtheta_r = 0.0;   // relative rolling angle increment, rad               (eq. 16)
  double radius_sum = 0.0; // r_A + r_B (2 r_A against a wall), m                 (eq. 35)
};

// Loads the contact puts on A, and the energy bookkeeping of the step.
struct ContactLoads {
  double f_n = 0.0;         // normal force F_N (>= 0), N
  double f_s = 0.0;         // sliding force F_s after the caps, N
  double f_r = 0.0;         // rolling force F_r after the caps, N
  double f_t = 0.0;         // total tangential F_s + F_r, N (eq. 26)
  double m_r = 0.0;         // rolling resistance moment M_r, N m
  double k_n_tangent = 0.0; // dF_N/du_N of the spring at this overlap, N/m
  double dissipated = 0.0;  // energy lost this step in dashpots and Coulomb slip, J
  bool sliding = false;     // the sliding or the total cap binds (the rolling cap alone: no)
};

struct ContactResult {
  ContactLoads loads;
  ContactHistory history;
};

// ---- The component laws ----

struct NormalResult {
  double f_n = 0.0;          // N, clipped at 0 (MODEL.md decision: no dashpot attraction)
  double k_tangent = 0.0;    // N/m
  double dissipated = 0.0;   // J
};
// Eqs. 34-35, secant reading F = k_N(u) u + c_N du/dt. Zero when u_n <= 0.
inline NormalResult normal_force(NormalLaw law, double k_n, double c_n, double u_n, double u_n_prev,
                          double radius_sum, double dt);

// Elastic energy of the normal spring at overlap u: integral of k_N(u) u du, J.
double normal_spring_energy(NormalLaw law, double k_n, double u_n, double radius_sum);

// One incremental spring-dashpot with a Coulomb cap: the shape shared by the sliding force
// (eqs. 20-22), the rolling force (eqs. 20-22) and the rolling moment (eqs. 23-25).
struct SpringDashpot {
  double k = 0.0;  // spring, N/m (N m/rad for the moment)
  double c = 0.0;  // dashpot, N s/m (N m s/rad)
};
struct CappedResult {
  double value = 0.0;      // acting force (or moment) after the cap
  double spring = 0.0;     // new spring value (reset to the cap when it binds)
  double dissipated = 0.0; // J
  bool capped = false;
};
// f* = spring - k du (trial), F* = f* - c du/dt. If |F*| <= cap: acts F*, stores f*.
// Else acts cap sign(F*) and the spring is clamped to the cap (no hidden over-stretch).
// The dashpot sits inside the cap, as in the paper (eq. 22 caps spring + dashpot).
CappedResult capped_spring_dashpot(SpringDashpot law, double spring, double increment,
                                   double cap, double dt);

// ---- The whole law, in the fixed order ----

// Mechanisms a scene may leave out at compile time ("model no more than a scene needs").
// The general law is ContactMechanisms{true, true}; a switched-off mechanism must give the
// same numbers as its zero coefficients (tested).
struct ContactMechanisms {
  bool rolling_force = true;   // k_r, c_r, mu_r
  bool rolling_moment = true;  // k_theta, c_theta, e
};

template <ContactMechanisms M = ContactMechanisms{}>
inline ContactResult contact_law(const ContactParams& p, const ContactIncrements& inc,
                          const ContactHistory& h, double dt);

}  // namespace rolldem

#include "contact_law_impl.h"
