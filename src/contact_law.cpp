#include "contact_law.h"

#include <cmath>

namespace rolldem {

NormalResult normal_force(NormalLaw law, double k_n, double c_n, double u_n, double u_n_prev,
                          double radius_sum, double dt) {
  NormalResult out;
  if (u_n <= 0.0) {
    // Opening: a spring still compressed at the previous step lets its energy go unused.
    if (u_n_prev > 0.0) out.dissipated = normal_spring_energy(law, k_n, u_n_prev, radius_sum);
    return out;
  }
  double k_secant = k_n;
  out.k_tangent = k_n;
  if (law == NormalLaw::exponential) {
    // Eq. 35: k_N = k_N0 exp(u/s), s = r_A + r_B; tangent d(k_N u)/du = k_N (1 + u/s).
    const double ratio = u_n / radius_sum;
    k_secant = k_n * std::exp(ratio);
    out.k_tangent = k_secant * (1.0 + ratio);
  }
  const double du = u_n - u_n_prev;
  const double spring = k_secant * u_n;
  const double trial = spring + c_n * du / dt;  // eq. 34
  if (trial >= 0.0) {
    out.f_n = trial;
    out.dissipated = c_n * du * du / dt;
  } else {
    // Clipped at zero (MODEL.md decision): the spring unloads transmitting nothing.
    out.dissipated = normal_spring_energy(law, k_n, std::max(u_n_prev, 0.0), radius_sum) -
                     normal_spring_energy(law, k_n, u_n, radius_sum);
  }
  return out;
}

double normal_spring_energy(NormalLaw law, double k_n, double u_n, double radius_sum) {
  if (u_n <= 0.0) return 0.0;
  if (law == NormalLaw::linear) return 0.5 * k_n * u_n * u_n;
  // integral_0^u k_n v exp(v/s) dv = k_n s [ (u - s) exp(u/s) + s ]; for u << s the bracket
  // cancels badly, so use the series s^2 [ x^2/2 + x^3/3 + x^4/8 + x^5/30 + ... ], x = u/s:
  // term_j = x^j (j-1) / j!  for j >= 2.
  const double s = radius_sum;
  const double x = u_n / s;
  if (x < 0.05) {
    double sum = 0.0, power = x, factorial = 1.0;
    for (int j = 2; j <= 12; ++j) {
      power *= x;
      factorial *= j;
      sum += power * (j - 1) / factorial;
    }
    return k_n * s * s * sum;
  }
  return k_n * s * ((u_n - s) * std::exp(x) + s);
}

}  // namespace rolldem
